"""The LaTeX subset of the hypotheses turned into MathML, for the self-contained HTML report."""

from __future__ import annotations

import html
import re

__all__ = ["tex_to_mathml", "tex_to_text"]


# ------------------------------------------------------------------ LaTeX subset -> MathML (hypotheses)

_TEX_SYMBOLS = {
    "le": "≤",
    "ge": "≥",
    "leq": "≤",
    "geq": "≥",
    "ne": "≠",
    "neq": "≠",
    "in": "∈",
    "to": "→",
    "infty": "∞",
    "pi": "π",
    "theta": "θ",
    "omega": "ω",
    "phi": "φ",
    "sigma": "σ",
    "gamma": "γ",
    "delta": "δ",
    "cdot": "·",
    "Leftrightarrow": "⇔",
    "Rightarrow": "⇒",
    "forall": "∀",
    "times": "×",
    "mathbb{R}": "ℝ",
    "pm": "±",
}
_TEX_OPS = set("+-=<>,;|()[]/!")
_TEX_FUNCS = {"inf", "max", "min", "sup", "lim", "sin", "cos", "tanh", "sqrt"}


def tex_to_mathml(tex: str) -> str:
    """Render the LaTeX subset the claims' hypotheses use as MathML (no network, no JavaScript).

    Supports letters, digits, operators, ``\\text{}``, ``\\mathrm{}``, ``_`` and ``^`` (braced or one token),
    ``\\frac{}{}``, ``\\sqrt{}``, ``\\left|``/``\\right|``, Greek letters and relations; spacing commands are
    dropped. Anything else is shown as text, never as raw LaTeX source.

    Parameters
    ----------
    tex : str
        LaTeX source of one formula, without ``$`` delimiters.

    Returns
    -------
    str
        A ``<math display="block">`` element in the MathML namespace.
    """
    pos = 0

    def group():
        nonlocal pos
        if pos < len(tex) and tex[pos] == "{":
            depth, start = 0, pos
            while pos < len(tex):
                if tex[pos] == "{":
                    depth += 1
                elif tex[pos] == "}":
                    depth -= 1
                    if depth == 0:
                        break
                pos += 1
            inner = tex[start + 1 : pos]
            pos += 1
            return inner
        return atom_src()

    def atom_src():
        nonlocal pos
        if pos >= len(tex):
            return ""
        if tex[pos] == "\\":
            m = pos + 1
            while m < len(tex) and tex[m].isalpha():
                m += 1
            if m == pos + 1:
                m += 1
            src = tex[pos:m]
            pos = m
            return src
        pos += 1
        return tex[pos - 1]

    def parse(src):
        nonlocal tex, pos
        saved = (tex, pos)
        tex, pos = src, 0
        out = []
        while pos < len(tex):
            ch = tex[pos]
            if ch.isspace() or ch == "&":
                pos += 1
                continue
            if ch in "_^":
                pos += 1
                sub = parse(group())
                base = out.pop() if out else "<mrow/>"
                out.append(
                    f"<m{'sub' if ch == '_' else 'sup'}>{base}<mrow>{sub}</mrow></m{'sub' if ch == '_' else 'sup'}>"
                )
                continue
            if ch == "{":
                out.append(f"<mrow>{parse(group())}</mrow>")
                continue
            if ch == "\\":
                cmd = atom_src()[1:]
                if cmd in (
                    ",",
                    " ",
                    ";",
                    "!",
                    "quad",
                    "qquad",
                    "big",
                    "Big",
                    "bigl",
                    "bigr",
                    "left",
                    "right",
                    "displaystyle",
                    "limits",
                ):
                    continue
                if cmd in ("text", "mathrm", "operatorname"):
                    word = group()
                    tag = "mtext" if cmd == "text" else "mi"
                    attr = ' mathvariant="normal"' if cmd != "text" else ""
                    out.append(f"<{tag}{attr}>{html.escape(word)}</{tag}>")
                    continue
                if cmd in ("frac", "tfrac", "dfrac"):
                    a, b = parse(group()), parse(group())
                    out.append(f"<mfrac><mrow>{a}</mrow><mrow>{b}</mrow></mfrac>")
                    continue
                if cmd == "sqrt":
                    out.append(f"<msqrt>{parse(group())}</msqrt>")
                    continue
                if cmd == "dot":
                    out.append(f"<mover>{parse(group())}<mo>˙</mo></mover>")
                    continue
                if cmd == "mathbb":
                    word = group()
                    out.append(f"<mi>{_TEX_SYMBOLS.get('mathbb{' + word + '}', word)}</mi>")
                    continue
                if cmd in ("{", "}"):
                    out.append(f"<mo>{cmd}</mo>")
                    continue
                if cmd in _TEX_FUNCS:
                    out.append(f'<mi mathvariant="normal">{cmd}</mi>')
                    continue
                sym = _TEX_SYMBOLS.get(cmd)
                if sym is not None:
                    tag = "mi" if cmd in ("pi", "theta", "omega", "phi", "sigma", "gamma", "delta", "infty") else "mo"
                    out.append(f"<{tag}>{sym}</{tag}>")
                else:
                    out.append(f"<mtext>{html.escape(cmd)}</mtext>")
                continue
            pos += 1
            if ch.isdigit() or ch == ".":
                num = ch
                while pos < len(tex) and (tex[pos].isdigit() or tex[pos] == "."):
                    num += tex[pos]
                    pos += 1
                out.append(f"<mn>{num}</mn>")
            elif ch.isalpha():
                out.append(f"<mi>{ch}</mi>")
            elif ch in _TEX_OPS:
                out.append(f"<mo>{html.escape(ch)}</mo>")
            else:
                out.append(f"<mtext>{html.escape(ch)}</mtext>")
        tex, pos = saved
        return "".join(out)

    body = parse(tex)
    return f'<math xmlns="http://www.w3.org/1998/Math/MathML" display="block"><mrow>{body}</mrow></math>'


_TEXT_WORDS = {"ne": "!=", "neq": "!=", "le": "<=", "leq": "<=", "ge": ">=", "geq": ">=", "cdot": "*", "infty": "inf"}


def tex_to_text(tex: str) -> str:
    """The same LaTeX subset as plain text for a terminal (``\\left|{v_{\\mathrm{ref}}}\\right|`` -> ``|v_ref|``).

    ``\\frac{a}{b}`` becomes ``a/b`` (parenthesised unless ``a`` and ``b`` are single tokens),
    ``\\sqrt{x}`` ``sqrt(x)``, ``\\text{}``/``\\mathrm{}`` their content, Greek letters and ``\\max``,
    ``\\inf`` their names, relations ``<=``, ``>=``, ``!=``; spacing commands become one space.

    Parameters
    ----------
    tex : str
        LaTeX source of one formula, without ``$`` delimiters.

    Returns
    -------
    str
        One line of plain text, runs of whitespace collapsed to one space.
    """
    s = tex
    s = re.sub(r"\\(?:text|mathrm|operatorname|mathit)\{([^{}]*)\}", r"\1", s)
    s = s.replace(r"\left", "").replace(r"\right", "")
    for _ in range(8):  # innermost first: a group without braces inside
        new = re.sub(r"\\sqrt\{([^{}]*)\}", r"sqrt(\1)", s)
        new = re.sub(
            r"\\frac\{([^{}]*)\}\{([^{}]*)\}",
            lambda m: "/".join(x if re.fullmatch(r"[\w.]+", x.strip()) else f"({x.strip()})" for x in m.groups()),
            new,
        )
        new = re.sub(r"(?<!\\frac)(?<!\\sqrt)(?<!\})\{([^{}]*)\}", r"\1", new)  # not an argument of frac/sqrt
        if new == s:
            break
        s = new
    s = re.sub(r"\\[,;:! ]", " ", s)
    s = re.sub(r"\\([A-Za-z]+)", lambda m: _TEXT_WORDS.get(m.group(1), m.group(1)), s)
    return " ".join(s.split())
