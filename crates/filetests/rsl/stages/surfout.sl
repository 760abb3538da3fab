// A surface shader that leaves base = color(s, t, Kd) for the atmosphere.
surface surfout(float Kd = 0.5; output varying color base = 0)
{
    base = color(s, t, Kd);
    Oi = 1;
    Ci = base;
}
