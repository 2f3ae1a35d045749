// labkit: replaces VTK's lighting code (the Light Impl tag) with a mirror or glass.
// labkit.render.envmap.gpu puts "#define ENV_MODE n" (0 reflect, 1 refract, 2 Blinn-Phong
// times the map) and "#define ENV_ROOM 0|1" in front: one compiled variant per use, so
// a software rasteriser never pays for the branches it does not take.
// Uniforms (declared by VTK): envEye, envView (identity unless R is looked up in eye
// space), envEta, envDispersion, envFresnel (0 or 1), envRoomHalf, envLight, envAmbient,
// envDiffuse, envSpecular, envShininess, envTint (a mirror's colour; white reflects all).
  vec3 envN = normalize(envNormal);
  // As in the lecture: the incident vector runs from the eye point to the surface.
  vec3 envI = envPosition - envEye;
  vec3 envR = reflect(envI, envN);
#if ENV_ROOM
  // A room of finite size: follow R to the wall it hits, look up that wall point.
  if (envRoomHalf > 0.0) {
    vec3 envFar = (sign(envR) * envRoomHalf - envPosition) / envR;
    envR = envPosition + min(envFar.x, min(envFar.y, envFar.z)) * envR;
  }
#endif
  vec3 envColour = texture(actortexture, envView * envR).rgb;
#if ENV_MODE == 1
  vec3 envU = normalize(envI);
  vec3 envEtas = envEta * vec3(1.0 - envDispersion, 1.0, 1.0 + envDispersion);
  vec3 envRefr;
  for (int c = 0; c < 3; ++c) {
    vec3 envT = refract(envU, envN, envEtas[c]);
    envRefr[c] = dot(envT, envT) > 0.0 ? texture(actortexture, envView * envT)[c]
                                       : envColour[c];
  }
  float envF0 = (1.0 - envEta) / (1.0 + envEta);
  envF0 = envF0 * envF0;
  float envCos = clamp(-dot(envN, envU), 0.0, 1.0);
  float envF = envFresnel * (envF0 + (1.0 - envF0) * pow(1.0 - envCos, 5.0));
  envColour = mix(envRefr, envColour, envF);
#elif ENV_MODE == 2
  // Blinn-Phong times the map, as in the lecture's reflectingSphere.
  vec3 envL = normalize(envLight);
  vec3 envV = normalize(-envI);
  vec3 envH = normalize(envL + envV);
  float envKd = max(dot(envN, envL), 0.0);
  float envKs = envKd > 0.0 ? pow(max(dot(envN, envH), 0.0), envShininess) : 0.0;
  envColour = (envAmbient + envKd * envDiffuse + envKs * envSpecular) * envColour;
#endif
  fragOutput0 = vec4(clamp(envColour * envTint, 0.0, 1.0), 1.0);
