"""Rewrite the shipped question templates from IQUAD's training CSVs:

    python -m hiprl.tasks.derive_templates [--questions DIR] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from hiprl.tasks.templates import IQUAD_QUESTIONS_DIR, TEMPLATES_PATH, derive_templates


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Derive IQUAD's question templates from its training CSVs.")
    parser.add_argument("--questions", type=Path, default=IQUAD_QUESTIONS_DIR, help="folder of IQUAD CSVs")
    parser.add_argument("--out", type=Path, default=TEMPLATES_PATH, help="JSON file to write")
    args = parser.parse_args(argv)
    templates = derive_templates(args.questions)
    provenance = {"source": "IQUAD V1 training questions, hiprl/data/iquad/questions/train (Apache 2.0)",
                  "made_by": "python -m hiprl.tasks.derive_templates"}
    args.out.write_text(json.dumps(provenance | templates, indent=2) + "\n")
    print(f"{args.out}: " + ", ".join(f"{len(found)} {kind}" for kind, found in templates.items()))


if __name__ == "__main__":
    main()
