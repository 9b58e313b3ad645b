% Rightmost characteristic roots of the Sec 3.3 example (3.27) at (Γ, τ, ω) = (800, 0.4, 10)
% with DDE-BIFTOOL's p_stabil (Chebyshev collocation of the generator and Newton correction,
% Breda-style, the method `lacs` uses), timed in process.
%
%   DDE_BIFTOOL_DIR=/path/to/DDE-Biftool REPS=20 octave --no-gui -q bench/peers/dde_roots.m
%
% DDE_BIFTOOL_DIR is a checkout of the DDE-BifTool/DDE-Biftool repository (the directory that
% holds ddebiftool/). Prints one line per repetition (CPU and wall seconds of p_stabil) and then
% the roots with Re λ ≥ MINREAL (default -10, the ten rightmost here) as `root,re,im`, the
% accuracy requested from the Newton correction being ROOT_ACCURACY (default 1e-10).
1;
crash_dumps_octave_core(false);  % no octave-workspace file if Octave stumbles at exit
base = getenv('DDE_BIFTOOL_DIR');
if isempty(base) || ~exist(fullfile(base, 'ddebiftool', 'p_stabil.m'), 'file')
  fprintf(2, 'dde_roots.m: set DDE_BIFTOOL_DIR to a DDE-Biftool checkout (with ddebiftool/p_stabil.m); got "%s"\n', base);
  exit(2);
end
addpath(fullfile(base, 'ddebiftool'), fullfile(base, 'ddebiftool_utilities'));
envnum = @(name, default) ifelse_num(getenv(name), default);
function v = ifelse_num(s, default)
  if isempty(s)
    v = default;
  else
    v = str2double(s);
    if isnan(v)
      fprintf(2, 'dde_roots.m: environment value "%s" is not a number\n', s);
      exit(2);
    end
  end
end
reps = envnum('REPS', 20);
minreal = envnum('MINREAL', -10);
acc = envnum('ROOT_ACCURACY', 1e-10);
gamma = envnum('GAMMA', 800); tau = envnum('TAU', 0.4); omega = envnum('OMEGA', 10);

% (3.27): z' = A0 z + A1 z(t - τ), parameters p = [Γ, τ, ω]
A0 = @(p) [1.1, 0, 0, 0; 0.1, -1, 1, 1; p(1), -p(1), 0, 0; -0.1 * p(3), 0, -p(3), -p(3)];
A1 = [-2, 0, 0, 1; zeros(3, 4)];
funcs = set_funcs('sys_rhs', @(x, p) A0(p) * x(:, 1) + A1 * x(:, 2), 'sys_tau', @() 2);
point = dde_stst_create('x', zeros(4, 1), 'parameter', [gamma, tau, omega]);
method = df_mthod('stst');
method.stability.minimal_real_part = minreal;
method.stability.root_accuracy = acc;
method.stability.max_number_of_eigenvalues = 40;
cpu = zeros(reps, 1); wall = zeros(reps, 1);
for k = 1:reps
  t0 = cputime(); tic();
  st = p_stabil(funcs, point, method.stability);
  wall(k) = toc(); cpu(k) = cputime() - t0;
  fprintf('rep,%d,%.6f,%.6f\n', k, cpu(k), wall(k));
end
l = st.l1;
[~, order] = sort(-real(l));
l = l(order);
for k = 1:numel(l)
  fprintf('root,%.15g,%.15g\n', real(l(k)), imag(l(k)));
end
fprintf('median,%.6f,%.6f\n', median(cpu), median(wall));
fprintf('version,octave %s\n', OCTAVE_VERSION);
