% Curves of Hopf points of the Sec 3.3 example (3.27) at ω = 10 over Γ ∈ [1, 5000], τ ∈ [0, 1],
% by DDE-BIFTOOL's br_contn (pseudo-arclength continuation of Hopf points in (log10 Γ, τ)),
% timed in process.
%
%   DDE_BIFTOOL_DIR=/path/to/DDE-Biftool SEEDS=branches.csv octave --no-gui -q bench/peers/hopf_branch.m
%
% DDE_BIFTOOL_DIR is a checkout of the DDE-BifTool/DDE-Biftool repository. SEEDS is the
% branches.csv that `lacs analyze hopf` writes (columns branch,gamma,tau_s,omega_hopf_rad_s):
% each curve is started from its middle point there (or another one, if the first correction
% fails near a fold) and continued both ways until it leaves the window, so both tools trace the same curves. STEP (default 0.01) is the first step and
% MAX_STEP (default 0.05) bounds the steps, in log10 Γ and in τ (s) alike; MAX_POINTS (default
% 1000) bounds the points per direction. Prints per curve `curve,K,points,gamma_min,gamma_max,cpu_s,wall_s` and the total
% `total,points,cpu_s,wall_s`.
1;
crash_dumps_octave_core(false);  % no octave-workspace file if Octave stumbles at exit
function v = envnum(name, default)
  s = getenv(name);
  if isempty(s)
    v = default;
  else
    v = str2double(s);
    if isnan(v)
      fprintf(2, 'hopf_branch.m: %s="%s" is not a number\n', name, s);
      exit(2);
    end
  end
end
base = getenv('DDE_BIFTOOL_DIR');
if isempty(base) || ~exist(fullfile(base, 'ddebiftool', 'br_contn.m'), 'file')
  fprintf(2, 'hopf_branch.m: set DDE_BIFTOOL_DIR to a DDE-Biftool checkout (with ddebiftool/br_contn.m); got "%s"\n', base);
  exit(2);
end
addpath(fullfile(base, 'ddebiftool'), fullfile(base, 'ddebiftool_utilities'));
seeds_file = getenv('SEEDS');
if isempty(seeds_file) || ~exist(seeds_file, 'file')
  fprintf(2, 'hopf_branch.m: set SEEDS to the branches.csv of `lacs analyze hopf`; got "%s"\n', seeds_file);
  exit(2);
end
omega = envnum('OMEGA', 10);
step = envnum('STEP', 0.01);
max_step = envnum('MAX_STEP', 0.05);
max_points = envnum('MAX_POINTS', 1000);
seeds = dlmread(seeds_file, ',', 1, 0);
if size(seeds, 2) < 3
  fprintf(2, '%s: expected columns branch,gamma,tau_s,omega_hopf_rad_s\n', seeds_file);
  exit(2);
end

% parameters p = [log10 Γ, τ, ω]
A0 = @(p) [1.1, 0, 0, 0; 0.1, -1, 1, 1; 10^p(1), -10^p(1), 0, 0; -0.1 * p(3), 0, -p(3), -p(3)];
A1 = [-2, 0, 0, 1; zeros(3, 4)];
funcs = set_funcs('sys_rhs', @(x, p) A0(p) * x(:, 1) + A1 * x(:, 2), 'sys_tau', @() 2);
bounds = {'min_bound', [1, 0; 2, 0], 'max_bound', [1, log10(5000); 2, 1], ...
          'max_step', [1, max_step; 2, max_step]};
total_points = 0; total_cpu = 0; total_wall = 0;
for b = unique(seeds(:, 1))'
  rows = seeds(seeds(:, 1) == b, :);
  t0 = cputime(); tic();
  % start from the middle point; near a fold the first correction can fail, then try others
  ok = false;
  for f = [1/2, 1/3, 2/3, 1/6, 5/6]
    s = rows(max(1, round(f * size(rows, 1))), :);
    try
      [st, ok] = SetupStst(funcs, 'x', zeros(4, 1), 'parameter', [log10(s(2)), s(3), omega], ...
                           'contpar', 1, 'step', 0);
      [hb, ok] = SetupHopf(funcs, st, 1, 'contpar', [1, 2], 'dir', 1, 'step', step, bounds{:});
    catch
      ok = false;
    end
    if ok
      break
    end
  end
  if ~ok
    fprintf(2, 'hopf_branch.m: no Hopf point found from curve %d of %s\n', b, seeds_file);
    continue
  end
  hb.method.continuation.plot = 0;
  [hb, ~, ~, ~] = br_contn(funcs, hb, max_points);
  hb = br_rvers(hb);
  [hb, ~, ~, ~] = br_contn(funcs, hb, max_points);
  wall = toc(); cpu = cputime() - t0;
  g = arrayfun(@(p) 10^p.parameter(1), hb.point);
  fprintf('curve,%d,%d,%.6g,%.6g,%.4f,%.4f\n', b, numel(hb.point), min(g), max(g), cpu, wall);
  fflush(stdout);
  total_points += numel(hb.point); total_cpu += cpu; total_wall += wall;
end
fprintf('total,%d,%.4f,%.4f\n', total_points, total_cpu, total_wall);
fprintf('version,octave %s\n', OCTAVE_VERSION);
