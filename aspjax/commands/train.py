"""``aspjax-train``: train the touch-reflex network and save it.

    aspjax-train [--config train.yaml] [--hidden 10] [--seed 0] [--steps 4000] [--out reflex.npz] [--force]
        [--compile-cache DIR | --no-compile-cache]

Flags override the YAML; the YAML may hold any TrainConfig field. Exit codes: 0 done,
1 the trained network misses the tolerance (nothing written), 2 bad input.
"""

from __future__ import annotations

import pathlib
import sys
import time

from aspjax.commands.common import CliParser, add_compile_arguments, from_compile_arguments
from aspjax.decoding import ConfigError, decode, read_yaml
from aspjax.train.io import ParamsFileError, save_params
from aspjax.train.reflex import TrainConfig, pattern_table, train_touch_network


def load_train_config(path: str | None, overrides: dict) -> TrainConfig:
    """TrainConfig from the YAML at ``path`` (if any) with ``overrides`` (flags) on top."""
    values = read_yaml(path) if path is not None else {}
    values.update({k: v for k, v in overrides.items() if v is not None})
    return decode(TrainConfig, values, path or "command line")


def format_table(table, tolerance: float) -> str:
    """The 32 bumper patterns' targets and outputs as a text table, with the errors above ``tolerance`` marked."""
    lines = ["pattern (u1..u5)   target (L, R)     output (L, R)       error", "-" * 66]
    for pattern, target, output, err in table:
        flag = "" if err <= tolerance else "  > tolerance"
        lines.append(
            f"{''.join(map(str, pattern)):<18} ({target[0]:+.2f}, {target[1]:+.2f})   ({output[0]:+.4f}, {output[1]:+.4f})   {err:.4f}{flag}"
        )
    worst = max(e for *_, e in table)
    lines.append(f"max error {worst:.4f} rad/s (tolerance {tolerance} rad/s)")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """The command (the module's doc): its exit code."""
    parser = CliParser(prog="aspjax-train", description="Train the touch-only reflex network (paper Section 4.1).")
    parser.add_argument("--config", help="YAML with TrainConfig fields")
    parser.add_argument("--hidden", type=int, help="tanh hidden units (default 10)")
    parser.add_argument("--seed", type=int, help="PRNG seed (default 0)")
    parser.add_argument("--steps", type=int, help="Adam steps (default 4000)")
    parser.add_argument("--learning-rate", type=float, dest="learning_rate")
    parser.add_argument("--out", default="reflex.npz", help="parameter file to write (default reflex.npz)")
    parser.add_argument("--force", action="store_true", help="overwrite --out if it exists")
    add_compile_arguments(parser)
    args = parser.parse_args(argv)
    try:
        config = load_train_config(args.config, {"hidden": args.hidden, "seed": args.seed, "steps": args.steps, "learning_rate": args.learning_rate})
        if pathlib.Path(args.out).exists() and not args.force:
            raise ConfigError(f"{args.out}: exists; pass --force to overwrite it")
        from_compile_arguments(args)
        t0 = time.perf_counter()
        params = train_touch_network(config)
        elapsed = time.perf_counter() - t0
        table = pattern_table(params)
        print(format_table(table, config.tolerance))
        print(f"trained in {elapsed:.1f} s ({config.steps} steps, {config.hidden} hidden units, seed {config.seed})")
        if max(e for *_, e in table) > config.tolerance:
            print(f"aspjax-train: error: some patterns miss the {config.tolerance} rad/s tolerance; nothing written (try more --steps)", file=sys.stderr)
            return 1
        digest = save_params(args.out, params, config, force=args.force)
        print(f"wrote {args.out} (sha256 {digest[:16]}...)")
        return 0
    except (ConfigError, ParamsFileError) as err:
        print(f"aspjax-train: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
