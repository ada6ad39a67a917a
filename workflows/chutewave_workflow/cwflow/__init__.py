"""The chutewave workflow's library, imported by the Snakefile's rules and by the scripts; no
defaults live here (they are in workflows/schemas/study.schema.yaml). One job per module:

- paths: run directories and the walls label;
- grid: the grid grammar, its expansion into runs and the checks of each (sub-)grid;
- walls: wall designs (parameters, class, text) and the checks of a wall mapping;
- runconfig: run settings, overrides and a run's config.yaml;
- study: Study, a config checked once, which serves runs, designs and run configs;
- figchoice: what each figure shows of the grid (its wall designs and runs, figure_choice), fig4's times;
- atomicio: hashes and atomic writes;
- provenance: commit, host, binaries, run-file attributes;
- plan: the plan table and `cwflow plan` (python3 workflows/scripts/cwflow.py plan).

Every public name is re-exported here, so that `cwflow.<name>` reaches it."""

from .atomicio import atomic_path, file_record, sha256_file, sha256_text, write_json_atomic, write_text_atomic
from .errors import StudyError
from .figchoice import (FigureChoice, design_of, fig4_times, fig5_walls, fig6_runs, fig6_walls, figure_choice,
                        grid_phis, nearest, pick_run, runs_of, scaled_times, seed_runs, wall_choice)
from .grid import (GRID_KEYS, check_axes, check_match, check_sub_grid, check_value, excluded, expand_grid, grid_points,
                   grid_values, sub_grids, wall_axes)
from .paths import (SIDES, WALL_KEYS, WALLS_LABEL_PATTERN, axis_name, fmt_value, parse_walls_label, phi_dir, run_dir,
                    run_label, runs_walls_pattern, walls_label)
from .plan import branch_plan_lines, load_checked_study, load_study, main, plan_table, seeds_text
from .provenance import (RUN_FORMAT, binary_version, environment, git_info, h5_root_attrs, iso_mtime, now_iso,
                         snakemake_version, study_configfiles)
from .runconfig import check_overrides, check_run_keys, merge, run_config, run_settings, with_analysis
from .study import Study, as_study, check_grid, grid_runs, make_run_config, wall_design, wall_designs
from .walls import (BUMPY_ONLY, axis_text, check_lattice_keys, check_mapping, design, design_record, inherited,
                    named_wall, run_setting, wall_class, wall_params, wall_text)
