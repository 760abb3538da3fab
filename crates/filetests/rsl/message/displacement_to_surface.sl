// displacement("name", var) in a surface shader reads a parameter of the
// displacement shader run before it on the same grid, as that shader left
// it (per point for a varying one); 0 and var untouched for an unknown name
// or a type that does not agree, and surface("name", var) gives 0 here (no
// surface shader has run yet). The grid's s is 0, 0.5, 1.
// grid: 3 1
// before: ../stages/dispout.sl amp=0.5
// expect: found = 1
// expect: b = 0 0.25 0.5
// expect: missing = 0
// expect: untouched = 7
// expect: tagfound = 1
// expect-string: tg = disp
// expect: wrongtype = 0
// expect: c = 3 3 3
// expect: fromsurface = 0
surface displacement_to_surface()
{
    float b = -1;
    float found = displacement("bump", b);
    float untouched = 7;
    float missing = displacement("nosuch", untouched);
    string tg = "";
    float tagfound = displacement("tag", tg);
    color c = 3;
    float wrongtype = displacement("bump", c);
    float k = 0;
    float fromsurface = surface("Kd", k);
    Ci = b;
}
