// An atmosphere (volume) shader reads the surface's and the displacement's
// parameters with surface() and displacement(): both ran before it on the
// same grid. s is 0, 0.5, 1 and t is 0 on this grid.
// grid: 3 1
// before: ../stages/dispout.sl amp=0.5
// before: ../stages/surfout.sl Kd=0.75
// expect: fs = 1
// expect: base = 0 0 0.75  0.5 0 0.75  1 0 0.75
// expect: fd = 1
// expect: b = 0 0.25 0.5
// expect: Ci = 0 0.25 1  0.5 0.25 1  1 0.25 1
volume atmosphere_reads_both()
{
    color base = 0;
    float fs = surface("base", base);
    float b = 0;
    float fd = displacement("bump", b);
    Ci = base + color(0, 0.25, 0.25);
}
