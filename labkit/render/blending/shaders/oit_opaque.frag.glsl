//VTK::Light::Impl
  // During the two weighted-OIT passes an opaque surface only writes depth: it adds
  // nothing to the sums (ONE, ONE) and keeps the revealage (ZERO, ONE_MINUS_SRC_COLOR).
  // Its alpha stays just above 0: VTK discards fragments whose alpha is 0, depth and all.
  if (oitPass != 0) {
    fragOutput0 = vec4(0.0, 0.0, 0.0, 1.0e-20);
  }
