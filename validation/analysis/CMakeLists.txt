# validation/analysis: curve analysis (inflection, fits, bootstrap). Filled in by its issue.
