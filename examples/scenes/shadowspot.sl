/*
 * shadowspot: the standard spotlight (RenderMan Interface 3.2, appendix)
 * with a shadow map. Light leaves `from` towards `to` in a cone of
 * half-angle `coneangle`, softened over `conedeltaangle` at its edge, with
 * cos^beamdistribution falloff across the beam and 1/d^2 with distance;
 * points the map sees hidden get (1 - shadow(...)) of it.
 */
light shadowspot(float intensity = 1; color lightcolor = 1;
                 point from = point "shader" (0, 0, 0);
                 point to = point "shader" (0, 0, 1);
                 float coneangle = radians(30);
                 float conedeltaangle = radians(5);
                 float beamdistribution = 2;
                 string shadowname = "";
                 float samples = 16, blur = 0.005, bias = 0.05)
{
    uniform vector A = normalize(to - from);
    uniform float outer = cos(coneangle);
    uniform float inner = cos(coneangle - conedeltaangle);
    illuminate(from, A, coneangle) {
        float cosangle = (L . A) / length(L);
        float atten = pow(cosangle, beamdistribution) / (L . L);
        atten *= smoothstep(outer, inner, cosangle);
        if (shadowname != "")
            atten *= 1 - shadow(shadowname, Ps, "samples", samples,
                                "blur", blur, "bias", bias);
        Cl = atten * intensity * lightcolor;
    }
}
