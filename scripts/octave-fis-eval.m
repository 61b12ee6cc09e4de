% Evaluates a MATLAB .fis engine in GNU Octave's fuzzy-logic-toolkit on a
% grid of inputs, as MATLAB's evalfis does (centroids sampled at 101 points).
%
% Usage: octave-cli --quiet scripts/octave-fis-eval.m ENGINE.fis GRID.csv
% GRID.csv: a header naming the input variables in the engine's order, then
% one row of numbers per evaluation. Prints a CSV: a header naming the output
% variables, then one row per grid row. Used by
% crates/fuzzynav/tests/interop_octave.rs to check that the .fis files
% fuzzynav writes load in Octave and compute the same outputs.
1;
args = argv();
if numel(args) != 2
  error("usage: octave-fis-eval.m ENGINE.fis GRID.csv");
end
pkg load fuzzy-logic-toolkit
fis = readfis(args{1});
grid = dlmread(args{2}, ",", 1, 0);
out = evalfis(grid, fis);
names = arrayfun(@(o) o.name, fis.output, "UniformOutput", false);
printf("%s\n", strjoin(names, ","));
for r = 1:rows(out)
  printf("%s\n", strjoin(arrayfun(@(x) sprintf("%.17g", x), out(r, :), "UniformOutput", false), ","));
end
