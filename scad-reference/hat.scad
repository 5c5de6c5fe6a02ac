// hat discs: rebuilt from its rule stack by tessera 0.1.0.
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
  // shape 1: primitive circle
  multmatrix(m3(5, 0, 0, 5, 0, 0)) circle(d = 1, $fn = 25);
}

module fabric() translate([0, 0]) square([50, 40]);

// --- tiling: 21 tiles, the motif centred on its bounds ([0.01, 0]) and placed ---
module tile(k) {
  // col 0, row 0
  if (k == 0) multmatrix(T([3.645, 6.938]) * R6(-120) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 9, row 0
  if (k == 1) multmatrix(T([47.315, 5.274]) * R6(120) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 16, row 0
  if (k == 2) multmatrix(T([8.11, 31.963]) * R6(-180) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 17, row 0
  if (k == 3) multmatrix(T([15.76, 18.713]) * R6(-180) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 18, row 0
  if (k == 4) multmatrix(T([20.855, 33.062]) * R6(60) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 19, row 0
  if (k == 5) multmatrix(T([15.435, 27.358]) * R6(-120) * R3(-1, 1) * T([-0.01, 0])) motif();
  // col 20, row 0
  if (k == 6) multmatrix(T([15.76, 9.879]) * R6(-180) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 22, row 0
  if (k == 7) multmatrix(T([28.505, 10.979]) * R6(60) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 23, row 0
  if (k == 8) multmatrix(T([23.085, 5.274]) * R6(-120) * R3(-1, 1) * T([-0.01, 0])) motif();
  // col 24, row 0
  if (k == 9) multmatrix(T([43.805, 28.646]) * R6(60) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 25, row 0
  if (k == 10) multmatrix(T([28.505, 28.646]) * R6(60) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 26, row 0
  if (k == 11) multmatrix(T([38.385, 17.059]) * R6(-60) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 27, row 0
  if (k == 12) multmatrix(T([36.155, 24.605]) * R6(120) * R3(-1, 1) * T([-0.01, 0])) motif();
  // col 28, row 0
  if (k == 13) multmatrix(T([24.365, 18.525]) * R6(120) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 29, row 0
  if (k == 14) multmatrix(T([31.06, 36.379]) * R6(-180) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 30, row 0
  if (k == 15) multmatrix(T([39.665, 36.192]) * R6(120) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 33, row 0
  if (k == 16) multmatrix(T([7.785, 17.059]) * R6(-60) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 34, row 0
  if (k == 17) multmatrix(T([3.645, 24.605]) * R6(-120) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 36, row 0
  if (k == 18) multmatrix(T([11.295, 2.521]) * R6(-120) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 38, row 0
  if (k == 19) multmatrix(T([38.71, 5.462]) * R6(-180) * R3(1, 1) * T([-0.01, 0])) motif();
  // col 40, row 0
  if (k == 20) multmatrix(T([46.99, 16.871]) * R6(0) * R3(1, 1) * T([-0.01, 0])) motif();
}

// --- relief: Extrude ---
module piece(k) {
  if (k == 0) linear_extrude(height = 1.2) tile(0);
  if (k == 1) linear_extrude(height = 1.2) tile(1);
  if (k == 2) linear_extrude(height = 1.2) tile(2);
  if (k == 3) linear_extrude(height = 1.2) tile(3);
  if (k == 4) linear_extrude(height = 1.2) tile(4);
  if (k == 5) linear_extrude(height = 2.2) tile(5);
  if (k == 6) linear_extrude(height = 1.2) tile(6);
  if (k == 7) linear_extrude(height = 1.2) tile(7);
  if (k == 8) linear_extrude(height = 2.2) tile(8);
  if (k == 9) linear_extrude(height = 1.2) tile(9);
  if (k == 10) linear_extrude(height = 1.2) tile(10);
  if (k == 11) linear_extrude(height = 1.2) tile(11);
  if (k == 12) linear_extrude(height = 2.2) tile(12);
  if (k == 13) linear_extrude(height = 1.2) tile(13);
  if (k == 14) linear_extrude(height = 1.2) tile(14);
  if (k == 15) linear_extrude(height = 1.2) tile(15);
  if (k == 16) linear_extrude(height = 1.2) tile(16);
  if (k == 17) linear_extrude(height = 1.2) tile(17);
  if (k == 18) linear_extrude(height = 1.2) tile(18);
  if (k == 19) linear_extrude(height = 1.2) tile(19);
  if (k == 20) linear_extrude(height = 1.2) tile(20);
}

// --- the solid: one 3-D union, evaluated by CGAL ---
union() {
  for (k = [0 : 20]) translate([0, 0, 0]) piece(k);
}
