"""``cftc derive`` and ``cftc report``: the claims of Theorem 1's proof, as lines, JSON or reports."""

from __future__ import annotations

import json

from toolkit.cli.claims import _run_claims, _stage_theorem1
from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _out, check_out_dir
from toolkit.cli.staging import Staging

__all__ = ["cmd_derive", "cmd_report"]


def cmd_derive(args) -> int:
    claims, _, total = _run_claims(args)
    failed = [c for c in claims if c.verdict == "fails"]
    _out(f"{len(claims)} claims, {len(failed)} failed, {total:.2f} s")
    if failed:
        _out("failed: " + ", ".join(c.id for c in failed))
    return EXIT_CHECK if failed else EXIT_OK


def cmd_report(args) -> int:
    check_out_dir(args.out)
    claims, desc, total = _run_claims(args, quiet=True)
    stage = Staging()
    _stage_theorem1(stage, args.out, claims, desc)
    stage.commit()
    failed = [c for c in claims if c.verdict == "fails"]
    _out(f"wrote {', '.join(str(p) for p in stage.files)} ({len(claims)} claims, {len(failed)} failed, {total:.2f} s)")
    return EXIT_CHECK if failed else EXIT_OK


def _derive_json(args) -> int:
    from toolkit.cli.guard import claims_json

    claims, _, total = _run_claims(args, quiet=True)
    code = EXIT_CHECK if any(c.verdict == "fails" for c in claims) else EXIT_OK
    _out(json.dumps(claims_json(claims, code, total), indent=2, sort_keys=True))
    return code
