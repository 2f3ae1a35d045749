//VTK::Light::Impl
  // cubet's fragments all carry alpha 0.5; drawn in VTK's opaque pass they keep the
  // depth test and depth writes on, with blending (SRC_ALPHA, ONE_MINUS_SRC_ALPHA).
  fragOutput0.a = faceAlpha;
