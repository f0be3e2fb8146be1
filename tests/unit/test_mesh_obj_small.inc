{ "fan.obj", 6, 5, 0x55f73e8a19a70020ull, 0xa8caefd41e8ab2e3ull,
	0x6ebc4c19cb0f1e1aull, 0x4a0687280892c018ull, 0x40a1e9b96073298aull,
	{ 3, 5, 0, 1, 0, 0, 0 } },
{ "neg.obj", 4, 3, 0x547652ae76066b33ull, 0x7bfc55d0144b89b2ull,
	0x0000000000000000ull, 0x65741bb4b6788f3aull, 0x085110bac1e1e4d7ull,
	{ 3, 3, 2, 0, 0, 0, 1 } },
{ "fin.obj", 5, 4, 0x4d98bc6c206a3fd3ull, 0x68065efe56195fe4ull,
	0x5e6768ff3a5d5527ull, 0xc433ec1d0fb30c53ull, 0xb7a9398b1bcfa4e3ull,
	{ 4, 4, 3, 0, 0, 0, 2 } },
{ "weld.obj", 4, 4, 0x547652ae76066b33ull, 0x2476ba0d1bd515f1ull,
	0x5ca564ff95b5de5eull, 0x0000000000000000ull, 0xb7a9398b1bcfa4e3ull,
	{ 5, 2, 3, 0, 1, 1, 1 } },
/*
 * degen.obj: OpenMesh refused its last triangle (4 3 0), which closes
 * (3 4 0) into a two-sided pillow, with "patch re-linking failed" (the
 * order of the two fans at vertex 0); every edge there has two faces
 * running it opposite ways, so the triangle can be linked: unlinked 0, not
 * OpenMesh's 1 (core/mesh_topology.c does not replay that refusal).
 */
{ "degen.obj", 5, 4, 0xf92b6deb27095620ull, 0x5a0860e444e05530ull,
	0x0000000000000000ull, 0x1833bb5117ef8755ull, 0xb7a9398b1bcfa4e3ull,
	{ 4, 3, 0, 0, 2, 0, 0 } },
{ "cube.obj", 8, 12, 0x29808945dcf523e3ull, 0x2ec3501ab3e3e823ull,
	0xa8231c6c24107d83ull, 0x0000000000000000ull, 0x3bd486171a412c43ull,
	{ 6, 0, 0, 11, 0, 0, 0 } },
