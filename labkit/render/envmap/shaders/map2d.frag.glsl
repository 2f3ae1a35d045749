// labkit: replaces VTK's lighting code (//VTK Light Impl) with its own
  // labkit envmap: 2-D environment maps in actortexture (a sampler2D).
  // envMapKind 0: OpenGL's sphere map (GL_SPHERE_MAP), looked up with R in eye space;
  // envMapKind 1: a latitude-longitude (Blinn-Newell) map, with R in world space.
  // envSky 1 draws the map along the view ray instead of reflecting it.
  vec3 envN = normalize(envNormal);
  vec3 envI = envPosition - envEye;
  vec3 envR = envSky == 1 ? envI : reflect(envI, envN);
  vec2 envST;
  if (envMapKind == 0) {
    // GL_SPHERE_MAP: u is the unit vector from the eye, n the normal, both in eye space.
    vec3 envU = normalize(envViewRotation * envI);
    vec3 envNE = normalize(envViewRotation * envN);
    vec3 envRE = envSky == 1 ? envU : reflect(envU, envNE);
    float envM = 2.0 * sqrt(envRE.x * envRE.x + envRE.y * envRE.y
                            + (envRE.z + 1.0) * (envRE.z + 1.0));
    envST = envM > 1e-6 ? vec2(envRE.x / envM + 0.5, envRE.y / envM + 0.5) : vec2(1.0, 0.5);
  } else {
    vec3 envD = normalize(envR);
    envST = vec2(atan(envD.x, -envD.z) / 6.28318530718 + 0.5,
                 acos(clamp(envD.y, -1.0, 1.0)) / 3.14159265359);
  }
  fragOutput0 = vec4(texture(actortexture, envST).rgb, 1.0);
