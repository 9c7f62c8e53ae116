"""``rtmschema rule CODE|SLUG`` and ``rtmschema rule --all``: a rule's docs, as ruff's ``rule``."""

from __future__ import annotations

import argparse
import json
import sys

from ..schema import rule_specs
from ..schema.docs import rule_section
from .errors import error


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "rule", help="print the docs of a rule (by code or slug), or of every rule",
        description="Print a rule's section of docs/rules.md (generated from the schemas): "
                    "code, slug, severity, what it finds, why it matters, how to fix it, and "
                    "its examples.")
    p.add_argument("rule", nargs="?", metavar="CODE|SLUG", help="e.g. RTM101 or time-order")
    p.add_argument("--all", action="store_true", help="every rule, in code order")
    p.add_argument("--format", choices=("text", "json"), default="text",
                   help="text: the Markdown docs (default); json: the rule's fields")
    p.set_defaults(func=run, parser=p)


def find(name: str) -> str | None:
    """The code of the rule named by its code (any case) or its slug."""
    specs = rule_specs()
    if name.upper() in specs:
        return name.upper()
    return next((code for code, r in specs.items() if r.slug == name), None)


def run(args: argparse.Namespace) -> int:
    if args.all == (args.rule is not None):
        args.parser.error("give one rule (a code or slug) or --all")
    specs = rule_specs()
    if args.all:
        codes = list(specs)
    else:
        code = find(args.rule)
        if code is None:
            error(f"{args.rule}: no rule has this code or slug (codes look like "
                  f"RTM101, slugs like time-order; `rtmschema rule --all` lists them)")
            return 2
        codes = [code]
    if args.format == "json":
        docs = [{"code": r.code, "name": r.slug, "severity": r.severity, "summary": r.summary,
                 "path": r.path, "doc": r.doc,
                 "parameters": {p.name: p.default for p in r.parameters.values()},
                 "explains": list(r.explains)} for r in (specs[c] for c in codes)]
        json.dump(docs if args.all else docs[0], sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        sys.stdout.write("\n".join("\n".join(rule_section(specs[c])).rstrip() + "\n"
                                   for c in codes))
    return 0
