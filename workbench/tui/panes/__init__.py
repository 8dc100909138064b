"""The app's tabs: cases, editor, runs, results, full output, plots, plugins."""
