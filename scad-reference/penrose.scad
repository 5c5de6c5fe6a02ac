// penrose drops: rebuilt from its rule stack by tessera 0.1.0.
// Render with: openscad --export-format binstl -o out.stl this.scad
OFFSET_FN = 50;

// --- Table 1 of the paper as OpenSCAD functions (column vectors) ---
function m3(a, b, c, d, tx, ty) = [[a, b, 0, tx], [c, d, 0, ty], [0, 0, 1, 0], [0, 0, 0, 1]];
function T(p) = m3(1, 0, 0, 1, p[0], p[1]);
function about(p, m) = T(p) * m * T(-p);
// R3 scaling, R4 mirroring (Kx, Ky = ±1, or about the line through a and b)
function R3(lx, ly) = m3(lx, 0, 0, ly, 0, 0);
function R4(kx, ky) = m3(kx, 0, 0, ky, 0, 0);
function R4line(a, b) = let (d = (b - a) / norm(b - a))
  about(a, m3(2 * d[0] * d[0] - 1, 2 * d[0] * d[1], 2 * d[0] * d[1], 2 * d[1] * d[1] - 1, 0, 0));
// R6 rotation (degrees), R7 the standard shear x' = x + Hx y, y' = Hy x + y
function R6(th) = m3(cos(th), -sin(th), sin(th), cos(th), 0, 0);
function R7(hx, hy) = m3(1, hx, hy, 1, 0, 0);
// R5 copy k: turned k·th and scaled s^k about the pivot p, then moved k·M
function R5(k, M, th, s, p) = T(k * M) * about(p, R6(k * th) * R3(pow(s, k), pow(s, k)));

// --- unit primitives: edge 1 (n-gons), diameter 1 (circles, stars) ---
function ngon(n) = let (r = 0.5 / sin(180 / n), a0 = -90 - 180 / n)
  [for (k = [0 : n - 1]) r * [cos(a0 + 360 * k / n), sin(a0 + 360 * k / n)]];
function star(n, q) = [for (k = [0 : 2 * n - 1])
  (k % 2 == 0 ? 0.5 : 0.5 * q) * [cos(90 + 180 * k / n), sin(90 + 180 * k / n)]];
// R9: B(t) = P0(1-t)^3 + 3P1(1-t)^2 t + 3P2(1-t)t^2 + P3 t^3, n steps after P0
function bez(p0, p1, p2, p3, t) =
  pow(1 - t, 3) * p0 + 3 * pow(1 - t, 2) * t * p1 + 3 * (1 - t) * t * t * p2 + pow(t, 3) * p3;
function bez_pts(p0, p1, p2, p3, n, last = true) = [for (k = [1 : n]) if (last || k < n) bez(p0, p1, p2, p3, k / n)];

// --- painting ---
// corners rounded to r: closing (concave corners), then opening (convex)
module fillet(r, fn) offset(r = r, $fn = fn) offset(r = -2 * r, $fn = fn) offset(r = r, $fn = fn) children();
module fillet_convex(r, fn) offset(r = r, $fn = fn) offset(delta = -r) children();
// a closed stroke of width w: the points within w/2 of the outline
module band(w) difference() { offset(r = w / 2, $fn = OFFSET_FN) children(); offset(r = -w / 2, $fn = OFFSET_FN) children(); }
module band_miter(w) difference() { offset(delta = w / 2) children(); offset(delta = -w / 2) children(); }
// an open stroke with round ends: a disc swept along the polyline
module path_stroke(p, w) for (i = [0 : len(p) - 2]) hull() { translate(p[i]) circle(d = w, $fn = OFFSET_FN); translate(p[i + 1]) circle(d = w, $fn = OFFSET_FN); }

// --- the motif: the primitive and the rule stack, 1 shapes painted and unioned ---
module motif() union() {
  // shape 1: primitive polygon
  fillet_convex(1.25, 18) multmatrix(m3(1, 0, 0, 1, 0, 0)) polygon([[0, 0], [10, 3], [0, 6]]);
}

module fabric() translate([0, 0]) square([50, 40]);

// --- tiling: 13 tiles, the motif centred on its bounds ([3.45, 3]) and placed ---
module tile(k) {
  // col 0, row 0
  if (k == 0) multmatrix(T([45.783, 23.02]) * R6(36) * R3(0.8, 0.8) * T([-3.45, -3])) motif();
  // col 2, row 0
  if (k == 1) multmatrix(T([34.295, 23.02]) * R6(18) * R3(1, 1) * T([-3.45, -3])) motif();
  // col 3, row 0
  if (k == 2) multmatrix(T([43.589, 29.773]) * R6(0) * R3(0.8, 0.8) * T([-3.45, -3])) motif();
  // col 10, row 0
  if (k == 3) multmatrix(T([25, 29.773]) * R6(90) * R3(1, 1) * T([-3.45, -3])) motif();
  // col 15, row 0
  if (k == 4) multmatrix(T([6.411, 29.773]) * R6(0) * R3(0.8, 0.8) * T([-3.45, -3])) motif();
  // col 18, row 0
  if (k == 5) multmatrix(T([15.705, 23.02]) * R6(162) * R3(1, 1) * T([-3.45, -3])) motif();
  // col 19, row 0
  if (k == 6) multmatrix(T([4.217, 23.02]) * R6(144) * R3(0.8, 0.8) * T([-3.45, -3])) motif();
  // col 21, row 0
  if (k == 7) multmatrix(T([4.217, 13.247]) * R6(18) * R3(1, 1) * T([-3.45, -3])) motif();
  // col 22, row 0
  if (k == 8) multmatrix(T([9.961, 5.341]) * R6(72) * R3(0.8, 0.8) * T([-3.45, -3])) motif();
  // col 25, row 0
  if (k == 9) multmatrix(T([19.256, 12.094]) * R6(54) * R3(1, 1) * T([-3.45, -3])) motif();
  // col 31, row 0
  if (k == 10) multmatrix(T([30.744, 12.094]) * R6(126) * R3(1, 1) * T([-3.45, -3])) motif();
  // col 32, row 0
  if (k == 11) multmatrix(T([45.783, 13.247]) * R6(162) * R3(1, 1) * T([-3.45, -3])) motif();
  // col 33, row 0
  if (k == 12) multmatrix(T([40.039, 5.341]) * R6(108) * R3(0.8, 0.8) * T([-3.45, -3])) motif();
}

// --- relief: Extrude ---
module piece(k) {
  if (k == 0) linear_extrude(height = 1.2) tile(0);
  if (k == 1) linear_extrude(height = 1.2) tile(1);
  if (k == 2) linear_extrude(height = 1.2) tile(2);
  if (k == 3) linear_extrude(height = 1.2) tile(3);
  if (k == 4) linear_extrude(height = 1.2) tile(4);
  if (k == 5) linear_extrude(height = 1.2) tile(5);
  if (k == 6) linear_extrude(height = 1.2) tile(6);
  if (k == 7) linear_extrude(height = 1.2) tile(7);
  if (k == 8) linear_extrude(height = 1.2) tile(8);
  if (k == 9) linear_extrude(height = 1.2) tile(9);
  if (k == 10) linear_extrude(height = 1.2) tile(10);
  if (k == 11) linear_extrude(height = 1.2) tile(11);
  if (k == 12) linear_extrude(height = 1.2) tile(12);
}

// --- the solid: one 3-D union, evaluated by CGAL ---
union() {
  for (k = [0 : 12]) translate([0, 0, 0]) piece(k);
}
