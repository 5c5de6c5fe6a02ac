// The default pattern's 2-D layout written by hand for OpenSCAD: the peer
// that bench/peers.sh times against `tessera export --format svg`.
// Same swirl: 8 squares from 44 mm, each turned 18° and scaled 0.85,
// corners filleted 2.5 mm on the centre line, 2 mm round-joined bands.
// `step` (Δx = Δy) and `n` (tiles a side) are passed with -D.
n = 20;
step = 48;
$fa = 7.2;   // 50 segments a turn, as tessera's stroke offsets
$fs = 0.01;
s0 = 44; units = 8; th = 18; lam = 0.85; r = 2.5; w = 2;
module rounded(s) { offset(r = r) square(s - 2 * r, center = true); }
module band(s) { difference() { offset(r = w / 2) rounded(s); offset(r = -w / 2) rounded(s); } }
module unit() { for (k = [0 : units - 1]) rotate(th * k) band(s0 * pow(lam, k)); }
union() for (i = [0 : n - 1], j = [0 : n - 1]) translate([i * step, j * step]) unit();
