// labkit: replaces VTK's lighting code (the Light Impl tag) with a skybox: the cube map
// seen along the ray from the eye; for a room of finite size (ENV_ROOM 1, a box around
// the origin) the direction from the room's centre, where the map was taken.
#if ENV_ROOM
  vec3 envDir = envPosition;
#else
  vec3 envDir = envPosition - envEye;
#endif
  fragOutput0 = vec4(texture(actortexture, envView * envDir).rgb, 1.0);
