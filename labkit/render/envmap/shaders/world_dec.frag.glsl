//VTK::Normal::Dec
in vec3 envPosition;
in vec3 envNormal;
