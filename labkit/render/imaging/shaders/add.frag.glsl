  // GPGPU matrix addition: the quad only triggers one fragment per matrix entry (or per
  // four entries when they are packed in r, g, b, a). Rendered into a float frame buffer,
  // the sum comes back exactly. Uniforms: matA, matB (sampler2D).
  fragOutput0 = texture(matA, tcoordVCVSOutput) + texture(matB, tcoordVCVSOutput);
