// Annular cell of finite height, meridional (r, z) plane:
// R_in <= r <= R_out, 0 <= z <= H. A structured mesh of quadrilaterals,
// the same as Geometry/Type = annulus builds: nr cells along r growing
// geometrically away from the inner cylinder (largest / smallest = grading,
// Discretization/Mesh grading), nz equal cells along z.
// Physical curves (the tags Boundary conditions/Mesh file names):
// inner, outer, bottom, top; physical surface: granular.
//
//   gmsh -2 -format msh4 annulus.geo -o annulus.msh     (meshes/make_meshes.sh)
//   gmsh -2 -setnumber H 0.02 -setnumber nz 10 annulus.geo -o shallow.msh
DefineConstant[ R_in = 0.06, R_out = 0.12, H = 0.04 ];  // m
DefineConstant[ nr = 30, nz = 20, grading = 4 ];

Point(1) = {R_in, 0, 0};
Point(2) = {R_out, 0, 0};
Point(3) = {R_out, H, 0};
Point(4) = {R_in, H, 0};
Line(1) = {1, 2};  // bottom, from the inner cylinder outwards
Line(2) = {2, 3};  // outer cylinder
Line(3) = {4, 3};  // top, from the inner cylinder outwards
Line(4) = {1, 4};  // inner cylinder
Curve Loop(1) = {1, 2, -3, -4};
Plane Surface(1) = {1};

// successive cells along r grow by q, so that the last is grading x the first
q = nr > 1 ? grading^(1 / (nr - 1)) : 1;
Transfinite Curve{1, 3} = nr + 1 Using Progression q;
Transfinite Curve{2, 4} = nz + 1;
Transfinite Surface{1};
Recombine Surface{1};

Physical Curve("inner") = {4};
Physical Curve("outer") = {2};
Physical Curve("bottom") = {1};
Physical Curve("top") = {3};
Physical Surface("granular") = {1};
