// A displacement shader that leaves values for the shaders after it:
// bump = amp * s (varying), tag = "disp" (uniform string).
displacement dispout(float amp = 0.25; output varying float bump = 0;
                     output string tag = "none")
{
    bump = amp * s;
    P += bump * normalize(N);
    N = calculatenormal(P);
    tag = "disp";
}
