"""The robustness study: the arena family, random starts, variants as data (padding exactly
neutral), the variants section's validation, and a short run of configs/robustness.yaml."""

import pathlib

import jax.numpy as jnp
import numpy as np
import pytest

from aspjax.sim import make_env
from aspjax.sim.arenas import LAYOUTS, START_CLEARANCE, _pose_clearance, free_space_mask, get_arena, random_start_poses
from aspjax.sweep import build_program, run
from aspjax.commands.sweep import main as sweep_main
from aspjax.sweep.config import from_dict, load_config, variant_configs
from aspjax.sweep.program import programs_of
from shapes import short

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", list(LAYOUTS))
@pytest.mark.parametrize("width, depth", [(0.55, 0.1), (0.7, None), (0.9, 0.3)])
def test_every_layout_builds_and_random_starts_are_clear_and_reachable(name, width, depth):
    arena = get_arena(name, width, depth)
    assert arena.corridor_width == width and len(arena.dead_end_zones) == 2
    poses = random_start_poses(arena, 3, seed=7)
    np.testing.assert_array_equal(poses, random_start_poses(arena, 3, seed=7))  # seeded
    assert not np.array_equal(poses, random_start_poses(arena, 3, seed=8))
    centres, reached = free_space_mask(arena)
    for pose in poses:
        assert _pose_clearance(arena, pose) >= START_CLEARANCE
        body = pose[:2] + (-0.0447) * np.array([np.cos(pose[2]), np.sin(pose[2])])
        assert reached[np.argmin(np.linalg.norm(centres - body, axis=1))]  # in the free space reached from the open area
    make_env(name, corridor_width=width, dead_end_depth=depth)  # MuJoCo compiles it


def test_layout_parameters_out_of_range_are_refused():
    with pytest.raises(ValueError, match="corridor_width must be in"):
        get_arena("corridor", 0.4)
    with pytest.raises(ValueError, match="leaves less than"):
        get_arena("corridor", 0.9, 0.5)
    with pytest.raises(ValueError, match="openbox has no corridor"):
        get_arena("openbox", 0.7)


def test_padded_walls_change_no_sensor_reading():
    plain, padded = make_env("corridor"), make_env("corridor", n_walls=41)
    assert padded.world.walls.shape == (41, 4) and plain.world.walls.shape == (25, 4)
    poses = jnp.asarray(random_start_poses(plain.arena, 16, 3), jnp.float32)
    for f in ("sonar_distances", "bumper_clearance"):
        a = np.asarray([getattr(plain, f)(p) for p in poses])
        b = np.asarray([getattr(padded, f)(p) for p in poses])
        np.testing.assert_array_equal(a, b)


BASE = dict(world={"arena": "corridor"}, start_poses=[], random_starts=1, rates=[0.0, 0.1], seeds=2, duration=10.0, record_every=125)


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_a_variant_computes_the_same_alone_and_beside_another_arena_and_network():
    """Padding walls (25 -> 41), zones and hidden units (10 and 14 -> 16) is exactly neutral,
    and each variant's trials are bit for bit those of its own sweep, whose program holds
    its world and network as constants where the study's reads them as data."""
    both = run(from_dict(SMALL_STUDY))
    # the corridor variant is the padded one in walls (25 -> 41); both networks pad to 16 units
    alone = run(from_dict(STUDY_BASE))  # the short shape: its program is compiled by other tests too
    assert both.metrics["collisions"][both.ids.variant == 0].sum() > 0  # the padded walls are touched
    for name, values in alone.metrics.items():
        np.testing.assert_array_equal(values, both.metrics[name][both.ids.variant == 0], err_msg=name)
    assert not np.array_equal(both.metrics["path_length_m"][both.ids.variant == 0], both.metrics["path_length_m"][both.ids.variant == 1])


def test_a_program_holds_its_params_as_constants_only_where_every_variant_has_the_same():
    from aspjax.rollout import shared_params

    alone = build_program([from_dict(STUDY_BASE)])
    shared = shared_params(alone.params)
    assert shared is not None and np.array_equal(shared.world.walls, alone.built[0].trial.params.world.walls)
    twice = build_program([c for _, c in variant_configs(from_dict(dict(STUDY_BASE, variants={"named": [{"name": "a"}, {"name": "b"}]})))])
    assert shared_params(twice.params) is not None  # two variants, one world and network: still constants
    assert shared_params(build_program([c for _, c in variant_configs(from_dict(SMALL_STUDY))]).params) is None


def test_variants_must_share_starts_rates_and_seeds():
    with pytest.raises(ValueError, match="more than data"):
        build_program([from_dict(BASE), from_dict(dict(BASE, seeds=3))])


@pytest.mark.parametrize("variants, words", [
    ({"grid": {"seeds": [1, 2]}}, "cannot vary 'seeds'"),
    ({"grid": {"train.hidden": 5}}, "non-empty list"),
    ({"grid": {"train.hidden": [0]}}, "variant hidden=0"),
    ({"grid": {"world.corridor_width": [0.3]}}, "world.corridor_width"),
    ({"grid": {"corridor_width": [0.3]}}, "world.corridor_width"),  # the old form's key: read, then refused for its value
    ({"named": [{"train.hidden": 5}]}, "with a 'name'"),
    ({"named": [{"name": "a"}, {"name": "a"}]}, "twice"),
    ({"other": 1}, "'grid'"),
    ({"grid": {"world.arena": ["bay"]}, "named": [{"name": "x", "world.nosuch": 1}]}, "cannot vary 'world.nosuch'"),
    ({"grid": {"world.control_dt": [0.016]}}, "cannot vary 'world.control_dt'"),
    ({"grid": {"train.seed": list(range(40)), "train.steps": list(range(1, 41))}}, "1,600 variants; at most 1000"),
    ({"grid": {"rule": ["hebbian"]}}, "section 'rule'"),
    ({"grid": {"rule": [{"kind": "magic"}]}}, "'rule.kind' has unknown value 'magic'"),
    ({"grid": {"rule.kind": ["asp", "hebbian"], "rule.dissociation_rate": [0.5]}}, "is not a parameter of rule 'hebbian'"),
    ({"grid": {"world": [{"arena": "bay"}]}}, "cannot vary 'world'"),
])
def test_bad_variants_are_one_line_errors(tmp_path, capsys, variants, words):
    import yaml

    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(dict(BASE, variants=variants)))
    assert sweep_main([str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err, err
    assert not (tmp_path / "out").exists()


def test_the_study_config_declares_at_least_24_variants_per_drive_in_five_programs():
    config = load_config(ROOT / "configs" / "robustness.yaml")
    named = variant_configs(config)
    # issue 52: >= 5 networks x >= 20 starts a variant (5 ARs x 1 seed, + 3 placebo seeds at rate 0)
    assert config.n_networks >= 5 and len(config.pose_numbers) >= 20
    assert config.n_trials == 5 * 20 * (5 * 1 + 3)
    assert {c.world.arena for _, c in named} == set(LAYOUTS)
    by_drive = {d: [c for _, c in named if c.world.drive == d] for d in ("kinematic", "dynamic")}
    assert len(by_drive["kinematic"]) >= 24 and len(by_drive["dynamic"]) >= 18
    # every geometry of the grid under both drives
    geometry = lambda c: (c.world.arena, c.world.corridor_width, c.world.dead_end_depth)
    grid = {geometry(c) for c in by_drive["dynamic"] if c.world.corridor_width is not None}
    assert len(grid) == 18 and grid <= {geometry(c) for c in by_drive["kinematic"]}
    programs = programs_of([c for _, c in named])
    # everything is data but the drive, the bumper colliders and the padded hidden width (hidden20's 32)
    assert len(programs) == 5


def test_networks_of_another_padded_width_run_in_a_program_of_their_own():
    """10 and 14 hidden units both pad to 16 and share a program; 20 pads to 32, which rounds
    differently, so it gets its own, and one program refuses the mix."""
    configs = [from_dict(dict(BASE, train={"hidden": h})) for h in (10, 14, 20)]
    assert programs_of(configs) == [[0, 1], [2]]
    with pytest.raises(ValueError, match="padded width"):
        build_program([configs[0], configs[2]])


#: The base of the small study: the short shape (tests/shapes.py) for 9.6 s, long enough for collisions.
STUDY_BASE = short(start_poses=[], random_starts=3, duration=9.6)  # the horseshoe has no named starts
#: A two-variant study of one program: the same program as the test above runs (compiled once).
SMALL_STUDY = dict(STUDY_BASE, variants={"named": [{"name": "corridor"}, {"name": "other", "world.arena": "horseshoe", "world.corridor_width": 0.55,
                                                                   "train.hidden": 14, "world.slip_noise": 0.2}]})


@pytest.mark.xdist_group("short")  # tests/shapes.py
def test_a_small_study_writes_every_output_and_a_rerun_rewrites_them(tmp_path, capsys, read_csv):
    import yaml

    path, out = tmp_path / "study.yaml", tmp_path / "study"
    path.write_text(yaml.safe_dump(SMALL_STUDY))
    argv = [str(path), "--out", str(out), "--quiet"]
    assert sweep_main(argv) == 0
    assert "2 variants in 1 program(s)" in capsys.readouterr().out
    rows = read_csv(out / "variants.csv")
    assert {r["variant"] for r in rows} == {"corridor", "other"} and "world.arena" in rows[0] and "world.corridor_width" in rows[0]
    assert len(rows) == 2 * 5 * 4  # variants x AR x (3 random starts + all)
    claims = read_csv(out / "claims.csv")
    assert {"variant", "claim", "verdict"} <= set(claims[0]) and {c["variant"] for c in claims} == {"corridor", "other"}
    assert "of 2**" in (out / "claims.md").read_text()
    assert (out / "claims.png").stat().st_size > 10_000
    trials = read_csv(out / "trials.csv")
    assert len(trials) == 2 * 3 * 5 * 1  # variants x starts x AR x seeds
    before = (out / "variants.csv").read_bytes()
    assert sweep_main(argv) == 0  # every chunk done: the outputs are rewritten, nothing compiled
    assert "already done" in capsys.readouterr().out
    assert (out / "variants.csv").read_bytes() == before
    assert sweep_main(argv + ["--fresh"]) == 0  # --fresh runs every program again
    assert "already done" not in capsys.readouterr().out and (out / "variants.csv").read_bytes() == before


@pytest.mark.slow  # its 5 programs compile for minutes; the small study above runs by default
def test_a_short_run_of_the_study_config_writes_every_output(tmp_path, capsys, read_csv):
    out = tmp_path / "study"
    # the shortest run the config allows (record_every 375 = 12 s), one seed: its five
    # programs' compilation is most of the time (drive, bumpers, padded hidden width)
    argv = [str(ROOT / "configs" / "robustness.yaml"), "--seeds", "1", "--duration", "12", "--out", str(out), "--quiet"]
    assert sweep_main(argv) == 0
    printed = capsys.readouterr().out
    assert "variants in 5 program(s)" in printed
    names = [n for n, _ in variant_configs(load_config(ROOT / "configs" / "robustness.yaml"))]
    rows = read_csv(out / "variants.csv")
    assert {r["variant"] for r in rows} == set(names) and "world.arena" in rows[0] and "world.corridor_width" in rows[0]
    assert len(rows) == len(names) * 5 * 21  # AR x (20 starts + all)
    claims = read_csv(out / "claims.csv")
    assert {"variant", "claim", "verdict"} <= set(claims[0])
    assert len({c["claim"] for c in claims}) >= 6 and {c["variant"] for c in claims} == set(names)
    text = (out / "claims.md").read_text()
    assert f"of {len(names)}**" in text
    assert (out / "claims.png").stat().st_size > 10_000
    assert len(read_csv(out / "trials.csv")) == len(names) * 5 * 20 * (5 * 1 + 3)  # networks x starts x (ARs x seeds + placebo seeds)
    # resumed: a second run finds every chunk done and writes the same tables
    before = (out / "variants.csv").read_bytes()
    assert sweep_main(argv) == 0
    assert (out / "variants.csv").read_bytes() == before
