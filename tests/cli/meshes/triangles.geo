// Bad input for tests/cli/mesh_file_bad_input.sh: the annular cell meshed
// with triangles (no Recombine Surface), which granulo's elements refuse.
R_in = 0.06; R_out = 0.12; H = 0.04;
Point(1) = {R_in, 0, 0}; Point(2) = {R_out, 0, 0};
Point(3) = {R_out, H, 0}; Point(4) = {R_in, H, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {4, 3}; Line(4) = {1, 4};
Curve Loop(1) = {1, 2, -3, -4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = 5; Transfinite Curve{2, 4} = 3;
Transfinite Surface{1};
Physical Curve("inner") = {4};
Physical Curve("outer") = {2};
Physical Curve("bottom") = {1};
Physical Curve("top") = {3};
Physical Surface("granular") = {1};
