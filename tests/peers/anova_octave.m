% Peer for the vodoe ANOVA engine: Octave statistics' anovan (sstype 3) on the designs that
% tests/peers/anova_car.R wrote into tests/fixtures/anova/ (run that first). Writes
% octave_<id>.csv (source, ss, df, F, p). The term matrix is passed explicitly: statistics 1.5.3
% builds a wrong one for 'model','interaction' with four or more factors. Its p is 1 - fcdf,
% so p-values below ~1e-12 are not reliable: the tests take small p from R only.
% Run from the repository root:   octave-cli --no-gui tests/peers/anova_octave.m
% (Octave 7.3.0, statistics 1.5.3 on Debian 12 produced the committed fixtures.)
pkg load statistics
1;
function c = read_csv (path)
  % a header line then comma-separated fields; numbers become doubles, other fields stay text
  lines = strsplit (strtrim (fileread (path)), "\n");
  c = {};
  for i = 1:numel (lines)
    f = strsplit (strtrim (lines{i}), ",");
    for j = 1:numel (f)
      v = str2double (f{j});
      if i > 1 && ! isnan (v)
        c{i, j} = v;
      else
        c{i, j} = f{j};
      end
    end
  end
end
dir = fullfile('tests', 'fixtures', 'anova');
cases = read_csv(fullfile(dir, 'cases.csv'));
names = {'A', 'B', 'C', 'D', 'E'};
for row = 2:rows(cases)
  id = cases{row, 1};
  k = cases{row, 2};
  model = cases{row, 4};
  data = read_csv(fullfile(dir, sprintf('data_%02d.csv', id)));
  n = rows(data) - 1;
  group = cell(1, k);
  for j = 1:k
    col = data(2:end, j);
    if ischar(col{1})
      group{j} = col;              % text levels (factor A)
    else
      group{j} = cell2mat(col);
    end
  end
  y = cell2mat(data(2:end, k + 1));
  % explicit term matrix: main effects, then 2-way, ... up to the model's order
  switch model
    case 'main', order = 1;
    case '2way', order = 2;
    otherwise, order = k;
  end
  M = [];
  for o = 1:order
    combos = nchoosek(1:k, o);
    for c = 1:rows(combos)
      t = zeros(1, k);
      t(combos(c, :)) = 1;
      M = [M; t];
    end
  end
  [p, tbl] = anovan(y, group, 'model', M, 'sstype', 3, 'display', 'off', 'varnames', names(1:k));
  fid = fopen(fullfile(dir, sprintf('octave_%02d.csv', id)), 'w');
  fprintf(fid, 'source,ss,df,F,p\n');
  for i = 2:rows(tbl)
    src = strrep(strrep(tbl{i, 1}, ':', '*'), ' ', '');
    if strcmp(src, 'Total'), continue; end
    if strcmp(src, 'Error')
      fprintf(fid, 'Error,%.17g,%d,NA,NA\n', tbl{i, 2}, tbl{i, 3});
    else
      fprintf(fid, '%s,%.17g,%d,%.17g,%.17g\n', src, tbl{i, 2}, tbl{i, 3}, tbl{i, 6}, tbl{i, 7});
    end
  end
  fclose(fid);
end
printf('wrote %d Octave tables to %s\n', rows(cases) - 1, dir);
