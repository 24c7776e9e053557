# validation/liggghts: the LIGGGHTS cross-check. Filled in by its issue.
