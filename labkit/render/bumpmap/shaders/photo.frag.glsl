//VTK::Light::Impl
  // A photograph of the peel on a lit sphere: the smooth sphere's diffuse lighting times
  // the photo's colour. The photo keeps the dimples' light and shade as they were when
  // it was taken; only the smooth shading follows the light. The texture holds half the
  // photo's colour, so that dimples brighter than the flat peel survive 8 bits.
  vec3 photoN = normalize(bumpPositionMC);
  vec3 photoL = normalize(lightPositionMC - bumpPositionMC);
  float photoKd = max(dot(photoN, photoL), 0.0);
  vec3 photo = 2.0 * texture(photoMap, tcoordVCVSOutput).rgb;
  gl_FragData[0] = vec4(photo * (ambientLevel + diffuseLevel * photoKd), 1.0);
