"""formsim's figures, as a package: the entry points scripts/plot_run.py (``formsim plot``) and
scripts/plot_compare.py (``formsim compare``) are thin wrappers around run.main and compare.main;
scripts/summarize_compare.py prints a comparison folder's table (summary.main).

  errors        InputError (exit 2) and SetupError (exit 1)
  data          summary.json and timeseries.csv of a run folder, read and checked
  style         figure size, matplotlib style, inks, the vehicle palette, labels
  figure        Figure(name, draw, min_vehicles), write_figures, and the helpers figures share
  cli           the entry points' output and exit-status conventions
  trajectories, bias, side_lengths, lyapunov, separation, network, formation_error, wind
                the figure families of one run, each with its FIGURES
  run           the run's figures: FAMILIES in order
  compare       the comparison overlays and their FIGURES
  summary       the table a comparison folder's JSON files hold, for `setup.sh run`

A new figure family is one new module with its FIGURES (drawing with figure's and style's
helpers): add it to run.FAMILIES, or give it its own main and a wrapper script beside the others.
Nothing here may write __pycache__ into the source tree: the wrappers set
sys.dont_write_bytecode before importing the package.
"""
