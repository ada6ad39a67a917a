"""chutewave's workflow: every Python module the Snakefile's rules and their scripts use. The rules
run the thin entry points in workflows/scripts/, which import from here; nothing is imported by a
bare top-level name, so that no installed distribution (PyTables' `tables`, say) can stand in for a
module of this package. This file imports nothing, so that a module's code closure
(codedeps.code_closure) holds only what that module runs.

- cwflow: the study itself (grid, walls, run configs, paths, plan, provenance, atomic writes);
- tables: what every table shares; aggregate, walldesign, shares, readings: the study's tables;
- branches, branch_jobs, branch_summary, hopf: continuation branches and their summary;
- outcome, run_provenance, fingerprint: a run's outcome and provenance, and
  the binaries' fingerprints;
- claims, report, archive: the verdicts, the report and its archive;
- figures and figs: the figure rules' dispatcher and one module per figure;
- codedeps: the modules a script runs, which its rule lists as inputs;
- wallgrammar: the engine's wall grammar, read from workflows/schemas/wall_grammar.json."""
