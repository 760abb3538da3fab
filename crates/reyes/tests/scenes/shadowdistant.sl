/*
 * A distant light with a shadow map: light travels from `from` to `to`;
 * Cl = intensity * lightcolor * (1 - shadow(shadowname, Ps)).
 */
light shadowdistant(float intensity = 1; color lightcolor = 1;
                    point from = point "shader" (0, 0, 0);
                    point to = point "shader" (0, 0, 1);
                    string shadowname = ""; float blur = 0; float bias = 0.1)
{
    solar(to - from, 0) {
        Cl = intensity * lightcolor;
        if (shadowname != "")
            Cl *= 1 - shadow(shadowname, Ps, "blur", blur, "bias", bias);
    }
}
