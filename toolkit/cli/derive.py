"""``cftc derive`` and ``cftc report``: the claims of Theorem 1's proof, as lines, JSON or reports."""

from __future__ import annotations

from toolkit.cli.claims import _run_theorem1, _stage_theorem1
from toolkit.cli.common import EXIT_CHECK, EXIT_OK, _out, check_out_dir, dumps
from toolkit.cli.staging import Staging

__all__ = ["cmd_derive", "cmd_report"]


def _exit_code(claims, verdicts, args=None) -> int:
    """0 only when every law is established and no claim about the model fails.

    With ``--baselines`` the baseline laws are comparison subjects: their verdicts are printed (the unsaturated
    laws are refuted for Theorem 1: (14) fails, and V with 1 - cos theta_e has a second zero) but do not gate.
    """
    if getattr(args, "baselines", False):
        from toolkit.cli.claims import baseline_subjects

        names = {n for n, _ in baseline_subjects()[0]}
        verdicts = {k: v for k, v in verdicts.items() if k not in names}
        claims = [c for c in claims if c.subject not in names]
    model_failed = any(c.verdict == "fails" and not c.subject for c in claims)
    return (
        EXIT_OK
        if verdicts and all(v.verdict == "established" for v in verdicts.values()) and not model_failed
        else (EXIT_CHECK)
    )


def cmd_derive(args) -> int:
    claims, verdicts, _, total = _run_theorem1(args)
    failed = [c for c in claims if c.verdict == "fails"]
    _out(f"{len(claims)} claims, {len(failed)} failed, {total:.2f} s")
    if failed:
        _out("failed: " + ", ".join(c.id for c in failed))
    for v in verdicts.values():
        _out(v.line())
    return _exit_code(claims, verdicts, args)


def cmd_report(args) -> int:
    check_out_dir(args.out)
    claims, verdicts, desc, total = _run_theorem1(args, quiet=True)
    stage = Staging()
    _stage_theorem1(stage, args.out, claims, desc, verdicts)
    stage.commit()
    failed = [c for c in claims if c.verdict == "fails"]
    _out(f"wrote {', '.join(str(p) for p in stage.files)} ({len(claims)} claims, {len(failed)} failed, {total:.2f} s)")
    return _exit_code(claims, verdicts, args)


def _derive_json(args) -> int:
    from toolkit.cli.guard import claims_json

    claims, verdicts, _, total = _run_theorem1(args, quiet=True)
    code = _exit_code(claims, verdicts, args)
    doc = claims_json(claims, code, total)
    notes = {c.id: c.note for c in claims}
    for item in doc["claims"]:
        item["note"] = notes.get(item["id"], "")  # the "why" of every claim, "not applicable" ones too
    doc["laws"] = [v.to_dict() for v in verdicts.values()]
    doc["theorem1"] = (
        "established"
        if code == EXIT_OK
        else "refuted"
        if any(v.verdict == "refuted" for v in verdicts.values()) or doc["failed"]
        else "not established"
        if any(v.verdict == "not established" for v in verdicts.values())
        else "not established on R"
        if any(v.verdict == "not established on R" for v in verdicts.values())
        else "not established"
    )
    _out(dumps(doc, indent=2, sort_keys=True))
    return code
