// The swirl speed fixture written by hand for OpenSCAD/CGAL: the peer
// that bench/peers.sh times against `tessera render`. n × n tiles, each 8
// squares from 20 mm turned 36° and scaled 0.9, 1.2 mm round-joined bands,
// extruded 2 mm, one 3-D union (CGAL). `step` and `n` come with -D.
n = 4;
step = 27;
$fa = 7.2;
$fs = 0.01;
s0 = 20; units = 8; th = 36; lam = 0.9; w = 1.2; h = 2;
module band(s) { difference() { offset(r = w / 2) square(s, center = true); offset(delta = -w / 2) square(s, center = true); } }
module unit() { for (k = [0 : units - 1]) linear_extrude(height = h) rotate(th * k) band(s0 * pow(lam, k)); }
union() for (i = [0 : n - 1], j = [0 : n - 1]) translate([i * step, j * step]) unit();
