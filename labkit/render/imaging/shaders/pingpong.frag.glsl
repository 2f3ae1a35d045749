  // Ping-pong iteration: each texel becomes the mean of its four neighbours, read from
  // the texture the previous pass rendered into. Added in the order its numpy twin
  // (labkit.imaging.neighbour_average) adds, so float results agree bit for bit.
  // Uniforms: source (sampler2D), copy_only (1: pass the start texture through).
  vec2 tc = tcoordVCVSOutput;
  vec2 d = 1.0 / vec2(textureSize(source, 0));
  float v = texture(source, tc).r;
  if (copy_only == 0) {
    v = 0.25 * (((texture(source, tc + vec2(d.x, 0.0)).r + texture(source, tc - vec2(d.x, 0.0)).r)
                 + texture(source, tc + vec2(0.0, d.y)).r) + texture(source, tc - vec2(0.0, d.y)).r);
  }
  fragOutput0 = vec4(v, v, v, 1.0);
