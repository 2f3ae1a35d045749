//VTK::Normal::Impl
// envModel is the modelling matrix (the actor's), envNormalMatrix what turns normals:
// its inverse transpose, or, "as coded" in the lecture, the untransposed matrix.
envPosition = (envModel * vertexMC).xyz;
envNormal = envNormalMatrix * normalMC;
