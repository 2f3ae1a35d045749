//VTK::Light::Impl
  // labkit envmap skybox: the cube map seen along the ray from the eye; for a room of
  // finite size (envRoomHalf > 0, a box around the origin) the direction from the
  // room's centre, where the map was taken.
  vec3 envDir = envRoomHalf > 0.0 ? envPosition : envPosition - envEye;
  if (envEyeSpace == 1) { envDir = envView * envDir; }
  fragOutput0 = vec4(texture(actortexture, envDir).rgb, 1.0);
