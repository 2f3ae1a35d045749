//VTK::Normal::Dec
// labkit envmap: world-space position and normal for the fragment shader.
out vec3 envPosition;
out vec3 envNormal;
