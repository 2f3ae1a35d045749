//VTK::Light::Impl
  // labkit envmap: a mirror (or glass) surface looking up the cube map actortexture.
  // Uniforms (declared by VTK): envEye, envView, envEyeSpace, envMode, envEta,
  // envDispersion, envFresnel, envRoomHalf, envLight, envAmbient, envDiffuse,
  // envSpecular, envShininess.
  vec3 envN = normalize(envNormal);
  // As in the lecture: the incident vector runs from the eye point to the surface.
  vec3 envI = envPosition - envEye;
  vec3 envR = reflect(envI, envN);
  vec3 envRay = envR;
  if (envRoomHalf > 0.0) {
    // A room of finite size: follow R to the wall it hits, look up that wall point.
    vec3 envFar = (sign(envR) * envRoomHalf - envPosition) / envR;
    envRay = envPosition + min(envFar.x, min(envFar.y, envFar.z)) * envR;
  }
  if (envEyeSpace == 1) { envRay = envView * envRay; }
  vec3 envColour = texture(actortexture, envRay).rgb;
  if (envMode == 1) {
    vec3 envU = normalize(envI);
    vec3 envRefr = envColour;
    vec3 envEtas = envEta * vec3(1.0 - envDispersion, 1.0, 1.0 + envDispersion);
    for (int c = 0; c < 3; ++c) {
      vec3 envT = refract(envU, envN, envEtas[c]);
      if (dot(envT, envT) > 0.0) {
        if (envEyeSpace == 1) { envT = envView * envT; }
        envRefr[c] = texture(actortexture, envT)[c];
      }
    }
    float envF = 0.0;
    if (envFresnel == 1) {
      float envF0 = (1.0 - envEta) / (1.0 + envEta);
      envF0 = envF0 * envF0;
      float envCos = clamp(-dot(envN, envU), 0.0, 1.0);
      envF = envF0 + (1.0 - envF0) * pow(1.0 - envCos, 5.0);
    }
    envColour = mix(envRefr, envColour, envF);
  } else if (envMode == 2) {
    // Blinn-Phong times the map, as in the lecture's reflectingSphere.
    vec3 envL = normalize(envLight);
    vec3 envV = normalize(-envI);
    vec3 envH = normalize(envL + envV);
    float envKd = max(dot(envN, envL), 0.0);
    float envKs = envKd > 0.0 ? pow(max(dot(envN, envH), 0.0), envShininess) : 0.0;
    envColour = (envAmbient + envKd * envDiffuse + envKs * envSpecular) * envColour;
  }
  fragOutput0 = vec4(clamp(envColour, 0.0, 1.0), 1.0);
