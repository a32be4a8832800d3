"""The standing of a crate's mutants across cargo-mutants runs.

A crate's run takes hours, so it is done in pieces (some files at a time,
resumed with --iterate after new tests); each piece's outcomes.json is kept
in target/mutants/CRATE/runs/ by scripts/mutants. This reads the mutants the
code has now (`cargo mutants --list`, passed on stdin, one name per line) and
gives each its latest outcome over the runs, in the order the runs were made:
a mutant whose line moved since it was tested counts as untested.

    python3 scripts/mutants_tally.py RUN.json... < names

Prints per file and in total: caught, timeout, missed, unviable, untested,
and the share of viable mutants (caught, timeout, missed) caught or timed
out; then the missed ones and the untested ones.
"""

import json
import sys
from collections import Counter, defaultdict

# cargo-mutants' outcome summaries, by the word this report uses.
SUMMARY = {
    "CaughtMutant": "caught",
    "Timeout": "timeout",
    "MissedMutant": "missed",
    "Unviable": "unviable",
}
COLUMNS = ["caught", "timeout", "missed", "unviable", "untested"]


def latest_outcomes(paths):
    """Mutant name -> its outcome in the last run that tested it."""
    latest = {}
    for path in paths:
        with open(path, encoding="utf-8") as f:
            runs = json.load(f)["outcomes"]
        for outcome in runs:
            mutant = outcome["scenario"]
            if not isinstance(mutant, dict) or "Mutant" not in mutant:
                continue  # the baseline
            word = SUMMARY.get(outcome["summary"])
            if word:
                latest[mutant["Mutant"]["name"]] = word
    return latest


def main():
    names = [line.strip() for line in sys.stdin if line.strip()]
    latest = latest_outcomes(sys.argv[1:])
    per_file = defaultdict(Counter)
    missed, untested = [], []
    for name in names:
        word = latest.get(name, "untested")
        per_file[name.split(":", 1)[0]][word] += 1
        if word == "missed":
            missed.append(name)
        elif word == "untested":
            untested.append(name)
    total = sum(per_file.values(), Counter())
    width = max(len(f) for f in list(per_file) + ["total"])

    def row(label, c):
        viable = c["caught"] + c["timeout"] + c["missed"]
        share = f"{100 * (c['caught'] + c['timeout']) / viable:.1f} %" if viable else "n/a"
        cells = " ".join(f"{c[k]:>8}" for k in COLUMNS)
        print(f"{label:<{width}} {cells} {share:>8}")

    print(f"{'file':<{width}} " + " ".join(f"{k:>8}" for k in COLUMNS) + "   caught")
    for name in sorted(per_file):
        row(name, per_file[name])
    row("total", total)
    for name in missed:
        print(f"missed: {name}")
    for name in untested:
        print(f"untested: {name}")


if __name__ == "__main__":
    main()
