% SLICOT's N4SID through Octave's control package (n4sid: IB01AD, IB01BD, IB01CD) as an external
% identification method of `vodoe run` (analysis.ident.methods):
%
%   analysis:
%     ident:
%       methods: [po-moesp, {name: octave-n4sid, order: 3, timeout: 120,
%                            command: [octave, --no-gui, -q, examples/ident/octave_n4sid.m, "{in}", "{out}"]}]
%
% Octave's `load` reads vodoe's input file (HDF5, numeric datasets only) into a struct; HDF5 is
% row-major and Octave column-major, so every matrix arrives transposed (u is m x T). The answer
% is written with jsonencode (Octave 7): A, B, C, K, innovation_cov as arrays of rows, x0.
%
% What the adapter adds to n4sid, and why:
%  - D: n4sid always estimates a feedthrough; vodoe's analysis has none (D = 0, the thesis'
%    choice), so the estimated D is left out.
%  - Sigma_e: n4sid's info.RY is the covariance of the subspace step's residuals (the Riccati
%    route), which on smooth inputs is far from the residuals of the predictor it gives (README,
%    "The noise model"); the adapter returns the covariance of the predictor's own one-step
%    residuals (A - K C, from n4sid's x0), which is what vodoe checks Sigma_e against.
% Needs octave and octave-control (Debian 12: apt-get install octave octave-control).
args = argv();
if numel(args) != 2
  error("usage: octave octave_n4sid.m IN.h5 OUT.json");
end
pkg load control
in = load(args{1});
u = in.u.';                      % T x m
y = in.y.';                      % T x l
n = in.order;
if n <= 0
  n = 3;
end
block_rows = 10;
dat = iddata(y, u, 1 / in.rate);
[sys, x0, info] = n4sid(dat, n, "s", block_rows);
[A, B, C, D] = ssdata(sys);
K = info.K;
% The one-step predictor x(t+1) = (A - K C) x + B u + K y, e = y - C x, from x0.
T = rows(y);
x = x0(:);
F = A - K * C;
e = zeros(size(y));
for t = 1:T
  e(t, :) = (y(t, :).' - C * x).';
  x = F * x + B * u(t, :).' + K * y(t, :).';
end
sigma = (e.' * e) / T;
answer = struct("A", A, "B", B, "C", C, "K", K, "innovation_cov", sigma, "x0", x0(:).');
fid = fopen(args{2}, "w");
fputs(fid, jsonencode(answer));
fclose(fid);
