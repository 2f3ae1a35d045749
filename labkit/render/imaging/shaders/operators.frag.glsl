  // Lecture 4: the fragment shader as an image operator. This snippet replaces
  // VTK's texture-coordinate tag (where VTK would multiply the colour by the texture). The quad
  // fills an n×m window with an n×m texture, so tcoordVCVSOutput sits on a texel centre
  // and d, one texel, is the lecture's "float d = 1.0/256.0" for any size.
  // Uniforms (declared by VTK): image (sampler2D), gain, centre (Sobel centre weight:
  // 2 standard, 3 the lecture's), spacing (d in texels). op (0 original, 1 enhance,
  // 2 Sobel, 3 pseudo-colour) is a constant declared before this snippet, one program
  // per operator: llvmpipe would run every branch for every fragment on a uniform op.
  vec2 tc = tcoordVCVSOutput;
  vec2 d = spacing / vec2(textureSize(image, 0));
  vec4 color = texture(image, tc);
  if (op == 1) {
    color = gain * abs(texture(image, tc + vec2(d.x, 0.0)) - texture(image, tc - vec2(d.x, 0.0)))
          + gain * abs(texture(image, tc + vec2(0.0, d.y)) - texture(image, tc - vec2(0.0, d.y)));
  } else if (op == 2) {
    // the eight neighbours, each read once: east, west, north, south and the corners
    vec4 e = texture(image, tc + vec2(d.x, 0.0)), w = texture(image, tc - vec2(d.x, 0.0));
    vec4 n = texture(image, tc + vec2(0.0, d.y)), s = texture(image, tc - vec2(0.0, d.y));
    vec4 ne = texture(image, tc + vec2(d.x, d.y)), se = texture(image, tc + vec2(d.x, -d.y));
    vec4 nw = texture(image, tc + vec2(-d.x, d.y)), sw = texture(image, tc - vec2(d.x, d.y));
    vec4 gx = centre * e + ne + se - centre * w - nw - sw;
    vec4 gy = centre * n + ne + nw - centre * s - se - sw;
    color = gain * sqrt(gx * gx + gy * gy);
  } else if (op == 3) {
    if (color.g < 0.5) color.g = 2.0 * color.g;
    else color.g = 2.0 - 2.0 * color.g;
    color.b = 1.0 - color.b;
  }
  fragOutput0 = vec4(color.rgb, 1.0);   // the lecture's gl_FragColor.w = 1.0
