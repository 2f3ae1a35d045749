//VTK::Light::Impl
  // Weighted blended OIT (McGuire & Bavoil 2013). oitPass 1 writes the premultiplied,
  // weighted colour for blendFunc(ONE, ONE); oitPass 2 writes alpha for the revealage
  // blendFunc(ZERO, ONE_MINUS_SRC_COLOR) over a white target. Their weight (10):
  // alpha * clamp(3e3 (1 - depth)^3, 1e-2, 3e3) of the window depth.
  if (oitPass == 1) {
    float a = fragOutput0.a;
    float w = a * clamp(3.0e3 * pow(1.0 - gl_FragCoord.z, 3.0), 1.0e-2, 3.0e3);
    fragOutput0 = vec4(fragOutput0.rgb * a, a) * w;
  } else if (oitPass == 2) {
    fragOutput0 = vec4(vec3(fragOutput0.a), 1.0);
  }
