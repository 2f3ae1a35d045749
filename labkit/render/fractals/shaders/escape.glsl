//VTK::Light::Dec
// labkit, lecture 5: the escape-time iteration, run by every fragment for itself.
// Uniforms (declared by VTK): center (vec2), size (float), pixels (vec2: width, height),
// maxIter (int), mode (int), julia (int), juliaC (vec2).
// mode 0 writes the count itself (red = count % 256, green = count / 256) for read-back;
// 1 mandelbrot2's colours, 2 mandelbrot1's, 3 smooth escape time, 4 grey counts.

// Pixel (i, j) samples x = cx + size (i/(W-1) - 1/2), as the lecture's loop does, and
// y likewise over size H/W. gl_FragCoord sits at pixel centres, i + 0.5.
vec2 labkitPixelPoint(vec2 fragCoord)
{
  vec2 ij = fragCoord - vec2(0.5);
  return center + size * vec2(ij.x / (pixels.x - 1.0) - 0.5,
                              (pixels.y / pixels.x) * (ij.y / (pixels.y - 1.0) - 0.5));
}

vec3 labkitSmooth(int count, float v)
{
  if (count >= maxIter)
  {
    return vec3(0.0);
  }
  float modulus = sqrt(max(v, 4.0));
  float nu = float(count) + 1.0 - log2(log2(modulus));
  float t = sqrt(clamp(nu / float(maxIter), 0.0, 1.0));
  vec3 wave = 0.5 + 0.5 * cos(6.283185307 * (3.0 * t + vec3(0.60, 0.45, 0.25)));
  return wave * clamp(8.0 * t, 0.0, 1.0);
}

vec4 labkitEscapeColour(vec2 fragCoord)
{
  vec2 p = labkitPixelPoint(fragCoord);
  vec2 z = (julia != 0) ? p : vec2(0.0);
  vec2 c = (julia != 0) ? juliaC : p;
  int count = maxIter;
  // Keep the squares: they give |z|^2 now and z^2 on the next iteration.
  float x2 = z.x * z.x;
  float y2 = z.y * z.y;
  float v = x2 + y2;
  // Four plain iterations between tests: a point that has not escaped has |z| <= 2, so
  // four more steps stay far below float32's limit. Only the block in which it escapes
  // is replayed step by step, to find the first iteration past |z|^2 > 4.
  int k = 0;
  for (; k + 4 <= maxIter; k += 4)
  {
    vec2 start = z;
    float startX2 = x2;
    float startY2 = y2;
    for (int i = 0; i < 4; ++i)
    {
      z.y = 2.0 * z.x * z.y + c.y;
      z.x = x2 - y2 + c.x;
      x2 = z.x * z.x;
      y2 = z.y * z.y;
    }
    v = x2 + y2;
    if (!(v <= 4.0))  // escaped in this block (a NaN counts as escaped too)
    {
      z = start;
      x2 = startX2;
      y2 = startY2;
      break;
    }
  }
  // The escaping block, or the last maxIter % 4 iterations, one step at a time.
  for (; k < maxIter; ++k)
  {
    z.y = 2.0 * z.x * z.y + c.y;
    z.x = x2 - y2 + c.x;
    x2 = z.x * z.x;
    y2 = z.y * z.y;
    v = x2 + y2;
    if (v > 4.0)
    {
      count = k;
      break;
    }
  }
#ifdef LABKIT_COUNTS_ONLY
  // The read-back window is compiled without the colourings: llvmpipe would pay for
  // every branch on `mode` as if it were taken.
  return vec4(float(count - 256 * (count / 256)) / 255.0, float(count / 256) / 255.0, 0.0, 1.0);
#else
  if (mode == 0)
  {
    return vec4(float(count - 256 * (count / 256)) / 255.0, float(count / 256) / 255.0, 0.0, 1.0);
  }
  float w = min(v, 1.0);  // the lecture colours by the magnitude, clamped to 1
  if (mode == 1)
  {
    return vec4(clamp(vec3(w, 0.5 * sin(3.0 * 3.14159265 * w) + 1.0,
                           0.5 * cos(19.0 * 3.14159265 * w) + 1.0), 0.0, 1.0), 1.0);
  }
  if (mode == 2)
  {
    return vec4(clamp(vec3(w, 0.5 * (sin(w * 3.14159265 / 180.0) + 1.0), 1.0 - w), 0.0, 1.0),
                1.0);
  }
  if (mode == 3)
  {
    return vec4(labkitSmooth(count, v), 1.0);
  }
  return vec4(vec3(float(count) / float(maxIter)), 1.0);
#endif
}
