//VTK::Light::Impl
  // OpenGL 2.1's fixed-function fog, recreated: z is the eye-plane distance.
  float fogZ = -vertexVC.z;
  float fogF;
  if (fogMode == 0) {
    fogF = (fogEnd - fogZ) / (fogEnd - fogStart);
  } else if (fogMode == 1) {
    fogF = exp(-fogDensity * fogZ);
  } else {
    fogF = exp(-(fogDensity * fogZ) * (fogDensity * fogZ));
  }
  fogF = fogEnabled == 1 ? clamp(fogF, 0.0, 1.0) : 1.0;
  // C' = f Cs + (1 - f) Cf
  fragOutput0.rgb = fogF * fragOutput0.rgb + (1.0 - fogF) * fogColor;
