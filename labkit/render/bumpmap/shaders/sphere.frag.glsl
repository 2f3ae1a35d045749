//VTK::Light::Impl
  // Bump mapping on a sphere centred at the model origin, per fragment. The tangent
  // frame follows the texture: T along +s (east), B along +t (north), N outward, and
  // the normal texture holds tangent-space normals as 0.5 n + 0.5.
  vec3 bumpN = normalize(bumpPositionMC);
  vec3 bumpT = vec3(-bumpPositionMC.y, bumpPositionMC.x, 0.0);
  bumpT = length(bumpT) > 1e-6 ? normalize(bumpT) : vec3(1.0, 0.0, 0.0);
  vec3 bumpB = cross(bumpN, bumpT);
  vec3 bumpTex = normalize(texture(normalMap, tcoordVCVSOutput).rgb * 2.0 - 1.0);
  vec3 bumpNormal = bumpTex.x * bumpT + bumpTex.y * bumpB + bumpTex.z * bumpN;
  vec3 bumpLight = normalize(lightPositionMC - bumpPositionMC);
  float bumpKd = max(dot(bumpNormal, bumpLight), 0.0);
  gl_FragData[0] = vec4(baseColor * (ambientLevel + diffuseLevel * bumpKd), 1.0);
