//VTK::Light::Impl
  // Bump mapping on the lecture's square, per fragment, in tangent space.
  // The normal texture holds 0.5 n + 0.5; its x, y, z run along T = +x, B = N x T = -z
  // and N = +y of the square (uniforms frameT, frameB, frameN). The light vector is taken
  // per fragment from the fragment's model position, so no interpolation error.
  // ambientProduct is 0 in bumpMap and 0.2 in bumpMap2.
  vec3 bumpNormal = texture(normalMap, tcoordVCVSOutput).rgb * 2.0 - 1.0;
  bumpNormal = normalize(bumpNormal * vec3(normalScale, normalScale, 1.0));
  vec3 bumpToLight = lightPositionMC - bumpPositionMC;
  vec3 bumpLight = vec3(dot(frameT, bumpToLight), dot(frameB, bumpToLight),
                        dot(frameN, bumpToLight));
  float bumpKd = max(dot(bumpNormal, normalize(bumpLight)), 0.0);
  vec3 bumpColor = vec3(min(ambientProduct + diffuseProduct * bumpKd, 1.0));
  if (embossMode == 1) {
    // two texture reads a texel apart, towards the light: the emboss of the heights
    vec2 bumpStep = normalize(bumpLight.xy + vec2(1e-6, 0.0)) * texelSize;
    float bumpHere = texture(heightMap, tcoordVCVSOutput).r;
    float bumpThere = texture(heightMap, tcoordVCVSOutput + bumpStep).r;
    bumpColor = vec3(clamp(0.5 + normalScale * (bumpHere - bumpThere), 0.0, 1.0));
  }
  gl_FragData[0] = vec4(bumpColor, 1.0);
