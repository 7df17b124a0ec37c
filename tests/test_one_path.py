"""One path: a plain sweep is a study of one variant (one run, one set of files), one
description of a world (its fields say which are per-trial data), one builder (the replay's
worlds are the sweep's), and the package's layers import downward only."""

import ast
import dataclasses
import pathlib
import re

import jax
import numpy as np
import pytest
import yaml

from aspjax.decoding import DATA, STRUCTURE, field_roles
from aspjax.sim import EnvConfig
from aspjax.sweep import build, build_program, dump_config, from_dict, load_config
from aspjax.sweep.program import programs_of
from aspjax.commands.sweep import main as sweep_main
from aspjax.sweep.config import DATA_KEYS, STRUCTURE_KEYS, SweepConfig, structure
from shapes import short

ROOT = pathlib.Path(__file__).resolve().parents[1]

#: A short sweep of the bay arena at the paper's geometry, from one random start.
BAY = dict(world={"arena": "bay", "corridor_width": 0.9, "dead_end_depth": 0.3}, start_poses=[], random_starts=1, rates=[0.0, 1.0],
           seeds=1, duration=0.64, chunk_seconds=0.64, record_every=5)


def _wall_geoms(model) -> dict[str, np.ndarray]:
    import mujoco

    walls = [i for i in range(model.ngeom) if (mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, i) or "").startswith("wall")]
    assert walls, "the model names its walls wall*"
    return {field: getattr(model, field)[walls] for field in ("geom_pos", "geom_quat", "geom_size")}


def test_replay_of_another_geometry_draws_the_sweeps_own_walls(tmp_path):
    import mujoco

    from aspjax.replay.frames import TopView
    from aspjax.replay.scene import scene_xml
    from aspjax.replay.simulate import find_trial, load_sweep, replay_trial

    (tmp_path / "resolved.yaml").write_text(dump_config(from_dict(dict(BAY, name="bay"))))
    config = load_sweep(tmp_path)
    replay = replay_trial(config, find_trial(config, 101, 1.0, 0))
    swept = build(config).env
    np.testing.assert_array_equal(replay.arena.walls, swept.arena.walls)  # the top view's walls are the sweep's
    scene = mujoco.MjModel.from_xml_string(scene_xml(replay.arena))  # and so are the 3-D view's: a box along each
    boxes = {int(name[4:]): scene.geom_pos[i] for i in range(scene.ngeom) if (name := mujoco.mj_id2name(scene, mujoco.mjtObj.mjOBJ_GEOM, i) or "").startswith("wall")}
    walls = np.asarray(swept.arena.walls)
    assert boxes and sorted(boxes) == [i for i, w in enumerate(walls) if np.hypot(w[2] - w[0], w[3] - w[1]) > 1e-6]
    for i, pos in boxes.items():
        np.testing.assert_allclose(pos[:2], (walls[i, :2] + walls[i, 2:]) / 2, atol=1e-5)
    default = build(SweepConfig()).env.arena.walls
    assert walls.shape != np.shape(default) or not np.array_equal(walls, default)  # and not the default corridor's
    view = TopView(replay, 64)
    try:
        assert view.frame(0).shape == (64, 64, 3)
    finally:
        view.close()


def test_the_3d_frames_of_two_geometries_differ(tmp_path):
    """What a user saw: two sweeps that differ only in width and depth drew identical walls."""
    import os
    import subprocess
    import sys

    script = f"""
import numpy as np
from aspjax.replay.scene import SceneView
from aspjax.replay.simulate import TrialReplay
from aspjax.sweep import build, from_dict
frames = []
for width, depth in ((0.55, 0.1), (0.9, 0.3)):
    raw = {BAY!r}
    raw["world"] = dict(raw["world"], corridor_width=width, dead_end_depth=depth)
    built = build(from_dict(raw))
    pose = np.zeros((1, 3))  # the same pose in both: only the walls differ
    replay = TrialReplay(built.config, 0, pose[0], pose, np.zeros((1, 5)), np.zeros((1, 16)), np.zeros(1), np.zeros(1), np.zeros(1), built.env)
    view = SceneView(replay, 96, "overview")
    frames.append(view.frame(0))
    view.close()
print("differ", int((frames[0] != frames[1]).any(axis=-1).sum()))
"""
    res = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600,
                         env=dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl")))
    assert res.returncode == 0, res.stderr[-2000:]  # .ci/run installs EGL where it is missing: no skip
    assert int(res.stdout.split()[-1]) > 100  # pixels that differ between the two arenas' frames


@pytest.mark.xdist_group("smoke")  # tests/shapes.py
def test_a_plain_sweep_and_a_one_variant_study_write_the_same_files(tmp_path, smoke, read_csv):
    raw = yaml.safe_load(smoke.read_text())
    study = dict(raw, variants={"named": [{"name": "smoke"}]})
    (tmp_path / "smoke.yaml").write_text(yaml.safe_dump(study))  # the same name: summary.md's title names the run
    plain, one = tmp_path / "plain", tmp_path / "one"
    assert sweep_main([str(smoke), "--out", str(plain), "--quiet"]) == 0
    assert sweep_main([str(tmp_path / "smoke.yaml"), "--out", str(one), "--quiet"]) == 0
    files = {p.name for p in plain.iterdir() if p.is_file() and not p.name.startswith((".", "checkpoint"))}
    study_files = {p.name for p in one.iterdir() if p.is_file() and not p.name.startswith((".", "checkpoint"))}
    assert files <= study_files and study_files - files == {"variants.csv", "claims.csv", "claims.md", "claims.png", "baseline.csv"}
    for name in sorted(files - {"trials.csv", "resolved.yaml", "run.txt"}):  # run.txt: this run's timings
        assert (plain / name).read_bytes() == (one / name).read_bytes(), name
    rows, study_rows = read_csv(plain / "trials.csv"), read_csv(one / "trials.csv")
    assert list(study_rows[0]) == ["variant", *rows[0]]  # the study adds the variant column, nothing else differs
    assert [{k: v for k, v in r.items() if k != "variant"} for r in study_rows] == rows and {r["variant"] for r in study_rows} == {"smoke"}
    assert {r["start_pose"] for r in rows} == {"1", "2", "3"} and "failed_step" in rows[0]


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_random_starts_are_labelled_r1_everywhere(tmp_path, read_csv):
    config = from_dict(short(name="random", start_poses=[], random_starts=3))  # 15 trials: the short shape's program (tests/shapes.py)
    path = tmp_path / "random.yaml"
    path.write_text(dump_config(config))
    assert sweep_main([str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    rows = read_csv(tmp_path / "out" / "trials.csv")
    assert {r["start_pose"] for r in rows} == {"r1", "r2", "r3"} and [r["trial"] for r in rows] == [str(i) for i in range(len(rows))]
    assert {r["start_pose"] for r in read_csv(tmp_path / "out" / "summary.csv")} == {"r1", "r2", "r3", "all"}
    assert "start r1" in (tmp_path / "out" / "summary.md").read_text()


def test_the_world_description_says_which_fields_are_data_and_which_structure():
    roles = field_roles(EnvConfig, "world.")
    assert {k for k, r in roles.items() if r == DATA} == {"world.arena", "world.corridor_width", "world.dead_end_depth", "world.slip_noise",
                                                         "world.sonar_noise"}
    assert {k for k, r in roles.items() if r == STRUCTURE} == {"world.bumper_colliders", "world.drive"}
    assert "world.control_dt" not in roles and "seeds" not in DATA_KEYS + STRUCTURE_KEYS  # fixed for a whole run
    assert set(roles) <= set(DATA_KEYS + STRUCTURE_KEYS) and {"network", "train.hidden"} <= set(DATA_KEYS)
    base = from_dict(dict(BAY))
    other = {"world.arena": "corridor", "world.corridor_width": 0.55, "world.dead_end_depth": 0.1, "world.slip_noise": 0.2,
             "world.sonar_noise": 0.0, "world.bumper_colliders": True, "world.drive": "dynamic"}
    for key, value in other.items():
        changed = dataclasses.replace(base, world=dataclasses.replace(base.world, **{key.split(".")[1]: value}))
        if roles[key] == DATA:  # one program, the difference is per-trial data (TrialParams.world)
            assert structure(changed) == structure(base) and programs_of([base, changed]) == [[0, 1]], key
            world = build_program([base, changed]).params.world
            assert any(not np.array_equal(leaf[0], leaf[1]) for leaf in jax.tree_util.tree_leaves(world)), key
        else:  # one program per value
            assert structure(changed) != structure(base) and programs_of([base, changed]) == [[0], [1]], key


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_a_config_in_the_old_form_is_read_with_one_note(tmp_path, capsys, smoke):
    raw = yaml.safe_load(smoke.read_text())
    world = raw.pop("world")
    old = dict(raw, arena=world.pop("arena"), corridor_width=None, world=world)  # null: the layout's default, its named starts
    (tmp_path / "old.yaml").write_text(yaml.safe_dump(old))
    notes = []
    config = load_config(tmp_path / "old.yaml", on_note=notes.append)
    assert len(notes) == 1 and "'world.arena'" in notes[0] and "'world.corridor_width'" in notes[0]
    assert config.world.arena == "corridor" and config.world.corridor_width is None
    new = dict(raw, world=dict(world, arena="corridor"))
    (tmp_path / "new.yaml").write_text(yaml.safe_dump(new))
    assert load_config(tmp_path / "new.yaml", {"name": "old"}) == config  # the same config, the same fingerprint
    with pytest.warns(FutureWarning, match="old form"):
        load_config(tmp_path / "old.yaml")
    # the CLI says it in one line and writes resolved.yaml in the new form
    assert sweep_main([str(tmp_path / "old.yaml"), "--out", str(tmp_path / "out"), "--seeds", "1", "--duration", "0.32", "--quiet"]) == 0
    err = [line for line in capsys.readouterr().err.splitlines() if "note" in line]
    assert len(err) == 1 and "old form" in err[0]
    resolved = yaml.safe_load((tmp_path / "out" / "resolved.yaml").read_text())
    assert "arena" not in resolved and resolved["world"]["arena"] == "corridor"


# -- the house -------------------------------------------------------------------------

def _layers() -> list[list[str]]:
    """docs/layout.md's first sentence: the layers, lowest first."""
    text = (ROOT / "docs" / "layout.md").read_text()
    line = re.search(r"Lower layers never import higher ones: (.*?)\.\n", text, re.S).group(1).replace("\n", " ")
    return [re.findall(r"`(\w+)`", part) for part in line.split("->")]


def _module_of(path: pathlib.Path) -> str:
    parts = path.relative_to(ROOT / "aspjax").with_suffix("").parts
    return parts[0]


def _runtime_nodes(path: pathlib.Path):
    """Every node of ``path``'s code, ``if typing.TYPE_CHECKING:`` blocks too: no import runs
    back up the layers, not even one for annotations."""
    return list(ast.walk(ast.parse(path.read_text())))


def _imports(path: pathlib.Path) -> set[str]:
    """Every aspjax module ``path`` imports, at any depth of its code (lazy imports too)."""
    found = set()
    for node in _runtime_nodes(path):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("aspjax.")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("aspjax") and node.level == 0:
            found.add(node.module)
            if node.module == "aspjax":  # submodules only (not aspjax.__version__)
                found |= {f"aspjax.{a.name}" for a in node.names if (ROOT / "aspjax" / a.name).exists() or (ROOT / "aspjax" / f"{a.name}.py").exists()}
    return {name.split(".")[1] for name in found if name.count(".") >= 1}


def test_no_import_runs_back_up_the_layers_of_docs_layout():
    layers = _layers()
    rank = {name: i for i, layer in enumerate(layers) for name in layer}
    modules = sorted((ROOT / "aspjax").rglob("*.py"))
    assert {_module_of(p) for p in modules} - {"__init__"} <= set(rank), "every top-level module of aspjax is in a layer of docs/layout.md"
    bad = []
    for path in modules:
        me = _module_of(path)
        if me == "__init__":
            continue
        for other in _imports(path):
            if rank[other] > rank[me]:
                bad.append(f"{path.relative_to(ROOT)} ({me}) imports {other}")
    assert not bad, bad


def test_no_two_modules_import_each_other_even_by_way_of_others():
    """No circle among aspjax's modules (lazy imports too; a package's __init__ importing its own submodules aside)."""
    def name(p):
        parts = p.relative_to(ROOT).with_suffix("").parts
        return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)

    paths = {name(p): p for p in (ROOT / "aspjax").rglob("*.py")}
    graph = {}
    for me, path in paths.items():
        found = set()
        for node in _runtime_nodes(path):
            if isinstance(node, ast.Import):
                found |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                found |= {node.module} | {f"{node.module}.{a.name}" for a in node.names}
        graph[me] = {m for m in found & set(paths) if m != me and not m.startswith(me + ".")}
    state, circles = {}, []

    def visit(m, trail):
        state[m] = "open"
        for other in sorted(graph[m]):
            if state.get(other) == "open":
                circles.append(trail[trail.index(other):] + [other])
            elif other not in state:
                visit(other, trail + [other])
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    assert not circles, circles


def test_only_the_builder_calls_make_env_outside_the_simulator():
    callers = []
    for path in sorted([*(ROOT / "aspjax").rglob("*.py"), *(ROOT / "benchmarks").glob("*.py"), *(ROOT / "examples").glob("*.py")]):
        if (ROOT / "aspjax" / "sim") in path.parents:
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and getattr(node.func, "id", getattr(node.func, "attr", None)) == "make_env":
                callers.append(str(path.relative_to(ROOT)))
    assert callers == ["aspjax/sweep/builder.py"], callers


def test_no_module_is_over_350_lines():
    long = {str(p.relative_to(ROOT)): n for p in (ROOT / "aspjax").rglob("*.py") if (n := len(p.read_text().splitlines())) > 350}
    assert not long, long


def test_no_kind_of_stimulus_is_compared_as_a_string_outside_it():
    hits = []
    for path in (ROOT / "aspjax").rglob("*.py"):
        if path.name == "stimulus.py":
            continue
        for i, line in enumerate(path.read_text().splitlines(), 1):
            if re.search(r"""(==|!=|\bin\b)\s*\(?["'](sonar|bell)["']|["'](sonar|bell)["']\s*(==|!=)""", line):
                hits.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not hits, hits


def test_compare_reads_the_old_formats_and_names_what_differs(tmp_path, capsys):
    from aspjax.commands.compare import main as compare_main

    old, new = tmp_path / "old", tmp_path / "new"
    old.mkdir()
    new.mkdir()
    (old / "trials.csv").write_text("variant,start_pose,rate,seed,collisions,failed\nv,101,0,0,3,0\nv,102,0,0,4,0\n")
    (new / "trials.csv").write_text("variant,trial,start_pose,rate,seed,collisions,failed,failed_step\nv,0,r1,0,0,3,0,-1\nv,1,r2,0,0,4,0,-1\n")
    (old / "variants.csv").write_text("variant,arena,rate,start_pose,n\nv,bay,0,101,30\n")
    (new / "variants.csv").write_text("variant,world.arena,rate,start_pose,n\nv,bay,0,r1,30\n")
    (old / "summary.md").write_text("same\n")
    (new / "summary.md").write_text("same\n")
    assert compare_main([str(old), str(new)]) == 0
    out = capsys.readouterr().out
    assert "only in new: trial, failed_step" in out and "collisions: identical" in out and "world.arena: identical" in out
    (new / "trials.csv").write_text("variant,trial,start_pose,rate,seed,collisions,failed,failed_step\nv,0,r1,0,0,3,0,-1\nv,1,r2,0,0,5,0,-1\n")
    assert compare_main([str(old), str(new)]) == 1
    assert "collisions: differs in 1 of 2 rows" in capsys.readouterr().out
    assert compare_main([str(old), str(tmp_path / "none")]) == 2


def test_the_readmes_first_screen_says_what_how_and_the_result():
    """What aspjax is, the two set-up commands and the result, in the README's first 60 lines."""
    first = "\n".join((ROOT / "README.md").read_text().splitlines()[:60])
    assert "pip install -e . && .venv/bin/aspjax-sweep configs/paper.yaml" in first
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()[-1]
    assert ci.replace("pip install -q ", "pip install ") in first  # CI runs the README's test command (quietly)
    assert "## Result" in first and "![" in first and "| the paper's claim |" in first


#: What the reports may import: NumPy, SciPy, matplotlib, the standard library, and these
#: JAX-free parts of aspjax (tests/test_one_path.py checks the import too, in a fresh process).
REPORT_IMPORTS = {"aspjax.columns", "aspjax.figure", "aspjax.draw", "aspjax.draw.world", "aspjax.sim", "aspjax.sim.robot", "aspjax.sim.arenas", "aspjax.processor",
                  "aspjax.compile_cache", "aspjax.tree_codec",
                  "aspjax.paradigms", "aspjax.paradigms.schedules"}


def test_the_reports_import_no_jax():
    """aspjax/reports (tables, claims, statistics, figures, study files, the stimuli's
    sections, summary.md) import only JAX-free modules, at any depth of their code, and
    importing all of them in a fresh process loads neither JAX nor MuJoCo."""
    import subprocess
    import sys

    reports = sorted((ROOT / "aspjax" / "reports").glob("*.py"))
    bad = []
    for path in reports:
        for node in _runtime_nodes(path):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module] if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module else []
            for name in names:
                top = name.split(".")[0]
                if top in ("jax", "jaxlib", "mujoco", "optax", "evosax", "flax") or (top == "aspjax" and not name.startswith("aspjax.reports") and name not in REPORT_IMPORTS):
                    bad.append(f"{path.name} imports {name}")
    assert not bad, bad
    modules = ", ".join(f"aspjax.reports.{p.stem}" for p in reports if p.stem != "__init__")
    code = f"import sys, {modules}; print(sorted(m for m in ('jax', 'jaxlib', 'mujoco') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "[]", out



def test_one_place_builds_the_batches_programs():
    """The sweep, the tune, the replay and one trial alone take their init and chunk functions
    from aspjax/rollout.py: nothing else scans the step, blocks a batch or compiles a trace."""
    pattern = re.compile(r"\b(measured_step|make_chunk_fn|blockwise|compile_traced|program_functions)\(")
    calls = []
    for path in sorted((ROOT / "aspjax").rglob("*.py")):
        if path.name in ("rollout.py", "compile_cache.py", "trial.py"):  # the factory, the cache, the step itself
            continue
        for node in _runtime_nodes(path):
            if isinstance(node, ast.Call) and pattern.match(ast.unparse(node.func).split(".")[-1] + "("):
                calls.append(f"{path.relative_to(ROOT)}:{node.lineno}: {ast.unparse(node.func)}")
    assert not calls, calls
    users = [p.relative_to(ROOT).as_posix() for p in (ROOT / "aspjax").rglob("*.py") if "CompiledProgram(" in p.read_text() and p.name != "rollout.py"]
    assert sorted(users) == ["aspjax/replay/simulate.py", "aspjax/sweep/driver.py", "aspjax/tune/search.py"], users


def test_no_command_line_main_is_over_60_lines():
    long = []
    for path in sorted((ROOT / "aspjax" / "commands").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and node.name == "main" and node.end_lineno - node.lineno + 1 > 60:
                long.append(f"{path.name}: {node.end_lineno - node.lineno + 1} lines")
    assert not long, long


def test_docs_layout_names_every_module():
    text = (ROOT / "docs" / "layout.md").read_text()
    named = set(re.findall(r"`(aspjax/[\w/]+\.py)`", text)) | {f"aspjax/{d}/" for d in re.findall(r"`aspjax/(\w+)/`", text)}
    missing = [p.relative_to(ROOT).as_posix() for p in sorted((ROOT / "aspjax").rglob("*.py")) if p.name != "__init__.py"
               and p.relative_to(ROOT).as_posix() not in named and f"aspjax/{p.relative_to(ROOT / 'aspjax').parts[0]}/" not in named
               and p.stem not in re.findall(r"`(\w+)(?:\.py)?`", text)]
    assert not missing, f"docs/layout.md does not say what these hold: {missing}"
