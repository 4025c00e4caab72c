// A cell that no built-in scene makes (tests/fem/test_mesh_file.cc,
// tests/cli/mesh_file_bad_input.sh): the annulus R_in = 60 mm, R_out = 120 mm
// with a conical bottom rising from z = 0 at the inner cylinder to 10 mm at
// the outer one, top at H = 40 mm; 12 x 6 quadrilaterals.
R_in = 0.06; R_out = 0.12; H = 0.04; rise = 0.01;
Point(1) = {R_in, 0, 0}; Point(2) = {R_out, rise, 0};
Point(3) = {R_out, H, 0}; Point(4) = {R_in, H, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {4, 3}; Line(4) = {1, 4};
Curve Loop(1) = {1, 2, -3, -4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = 13; Transfinite Curve{2, 4} = 7;
Transfinite Surface{1};
Recombine Surface{1};
Physical Curve("inner") = {4};
Physical Curve("outer") = {2};
Physical Curve("bottom") = {1};
Physical Curve("top") = {3};
Physical Surface("granular") = {1};
