"""`asvsim eval-seg`: pixel-wise per-class IoU, precision and recall of predicted segmentations.

    asvsim eval-seg --pred DIR --gt DIR [--classes water,sky,obstacle] [--json] [--out FILE]

DIR: folders of label PNGs (uint8 SemanticClass per pixel, as the semantic/ folder of an asvsim
dataset; a dataset folder itself works too), matched by file name. Classes: SemanticClass names
(water, sky, vessel, buoy, ...) and "obstacle" (everything but water and sky). Prints a table
(percent) or, with --json, the JSON {class: {iou, precision, recall, tp, fp, fn}, mean, images,
pixels}; --out also writes that JSON to a file.
"""

from __future__ import annotations

import argparse

from asvsim.datasets.metrics import evaluate_folders, format_table, to_json


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `eval-seg` subcommand."""
    p = subparsers.add_parser(
        "eval-seg",
        help="per-class IoU / precision / recall of segmentations",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--pred", required=True, help="folder of predicted label PNGs")
    p.add_argument("--gt", required=True, help="folder of ground-truth label PNGs (or a dataset folder)")
    p.add_argument("--classes", default="water,sky,obstacle", help="comma-separated (default water,sky,obstacle)")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--out", default=None, help="also write the JSON here")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run `asvsim eval-seg`."""
    classes = [c.strip() for c in args.classes.split(",") if c.strip()]
    if not classes:
        raise ValueError("--classes must name at least one class")
    res = evaluate_folders(args.pred, args.gt, classes)
    text = to_json(res)
    if args.out:
        from asvsim.datasets.io import atomic_write

        atomic_write(args.out, (text + "\n").encode())
    print(text if args.json else format_table(res, classes))
    return 0
