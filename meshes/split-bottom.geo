// Split-bottom cell (Fenistein - van Hecke), meridional (r, z) plane:
// R_in <= r <= R_out, 0 <= z <= H, the bottom split at R_s into an inner
// disc and an outer ring. A structured mesh of quadrilaterals, the same as
// Geometry/Type = split bottom builds: n cells along r, of equal width on
// both sides of the split (round(n (R_s - R_in) / (R_out - R_in)) inside),
// so that a vertex line runs through R_s; nz equal cells along z.
// Physical curves (the tags Boundary conditions/Mesh file names):
// inner, outer, bottom disc, bottom ring, top; physical surface: granular.
//
//   gmsh -2 -format msh4 split-bottom.geo -o split-bottom.msh   (meshes/make_meshes.sh)
//   gmsh -2 -setnumber H 0.05 split-bottom.geo -o split-bottom-50mm.msh
DefineConstant[ R_in = 0.065, R_s = 0.085, R_out = 0.105, H = 0.03 ];  // m
DefineConstant[ n = 40, nz = 30 ];

n_in = Floor(n * (R_s - R_in) / (R_out - R_in) + 0.5);
If (n_in < 1)
  n_in = 1;
EndIf
n_out = n > n_in ? n - n_in : 1;

Point(1) = {R_in, 0, 0};
Point(2) = {R_s, 0, 0};
Point(3) = {R_out, 0, 0};
Point(4) = {R_out, H, 0};
Point(5) = {R_s, H, 0};
Point(6) = {R_in, H, 0};
Line(1) = {1, 2};  // bottom disc
Line(2) = {2, 3};  // bottom ring
Line(3) = {3, 4};  // outer cylinder
Line(4) = {5, 4};  // top, outer part
Line(5) = {6, 5};  // top, inner part
Line(6) = {1, 6};  // inner cylinder
Line(7) = {2, 5};  // inside the cell, above the split (no tag)
Curve Loop(1) = {1, 7, -5, -6};
Curve Loop(2) = {2, 3, -4, -7};
Plane Surface(1) = {1};
Plane Surface(2) = {2};

Transfinite Curve{1, 5} = n_in + 1;
Transfinite Curve{2, 4} = n_out + 1;
Transfinite Curve{3, 6, 7} = nz + 1;
Transfinite Surface{1, 2};
Recombine Surface{1, 2};

Physical Curve("inner") = {6};
Physical Curve("outer") = {3};
Physical Curve("bottom disc") = {1};
Physical Curve("bottom ring") = {2};
Physical Curve("top") = {4, 5};
Physical Surface("granular") = {1, 2};
