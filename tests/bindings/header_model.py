"""A model of include/facetrack.h: its functions, structs, callbacks and constants.

Parses the one public header with regular expressions. That is enough because the
header follows a strict style (design.md): `FT_API ret name(params);` functions,
`typedef struct name { fields } name;` structs, `typedef enum`, `#define FT_X int`.
Anything the parser does not recognise in a struct body or an FT_API line is an
error, so a new construct cannot be silently skipped.
"""
import dataclasses
import re
from typing import Dict, List, Optional, Tuple


@dataclasses.dataclass(frozen=True)
class CType:
    """A C type reduced to what a binding must mirror: base name, pointer depth, const."""
    base: str              # "uint32_t", "ft_frame", "char", "void", "ft_state_callback"
    pointers: int = 0
    const: bool = False

    def __str__(self):
        return ("const " if self.const else "") + self.base + "*" * self.pointers


@dataclasses.dataclass(frozen=True)
class Field:
    name: str
    type: CType
    dims: Tuple[int, ...] = ()   # array lengths, outermost first


@dataclasses.dataclass(frozen=True)
class Param:
    name: str
    type: CType


@dataclasses.dataclass(frozen=True)
class Function:
    name: str
    result: CType
    params: Tuple[Param, ...]


@dataclasses.dataclass
class Header:
    functions: Dict[str, Function]
    structs: Dict[str, List[Field]]         # in header order, fields in order
    callbacks: Dict[str, Function]          # function-pointer typedefs
    constants: Dict[str, int]               # #define FT_* and enum values
    opaque: List[str]                       # typedef struct x x; without a body
    enums: Dict[str, Dict[str, int]]
    typedefs: Dict[str, str]                # typedef int32_t ft_status;


def _strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def parse_type(text):
    text = text.strip()
    const = bool(re.match(r"const\b", text))
    text = re.sub(r"\bconst\b", " ", text)
    pointers = text.count("*")
    base = text.replace("*", " ").split()
    if len(base) != 1:
        raise ValueError(f"cannot parse C type {text!r}")
    return CType(base[0], pointers, const)


def _eval_int(expr, constants):
    expr = expr.strip()
    for name in re.findall(r"\b[A-Z_][A-Z0-9_]*\b", expr):
        if name in constants:
            expr = re.sub(rf"\b{name}\b", str(constants[name]), expr)
    if not re.fullmatch(r"[0-9()+\-*/ <>|]+", expr):
        return None
    return int(eval(expr, {"__builtins__": {}}))  # digits and operators only, checked above


def _split_declarator(decl):
    """'*name[3][2]' -> ('name', pointer count, ['3', '2'])."""
    decl = decl.strip()
    m = re.fullmatch(r"(\**)\s*([A-Za-z_]\w*)\s*((?:\[[^\]]+\]\s*)*)", decl)
    if not m:
        raise ValueError(f"cannot parse declarator {decl!r}")
    return m.group(2), len(m.group(1)), re.findall(r"\[([^\]]+)\]", m.group(3))


def _parse_fields(body, constants):
    fields = []
    for stmt in body.split(";"):
        stmt = " ".join(stmt.split())
        if not stmt:
            continue
        m = re.match(r"((?:const\s+)?[A-Za-z_]\w*)\s+(.*)$", stmt)
        if not m:
            raise ValueError(f"cannot parse struct field {stmt!r}")
        base_text, declarators = m.group(1), m.group(2)
        for decl in declarators.split(","):
            name, ptrs, dims = _split_declarator(decl)
            base = parse_type(base_text)
            lengths = []
            for d in dims:
                v = _eval_int(d, constants)
                if v is None:
                    raise ValueError(f"array length {d!r} of {name} is not a known constant")
                lengths.append(v)
            fields.append(Field(name, CType(base.base, ptrs, base.const), tuple(lengths)))
    return fields


def _parse_params(text):
    text = " ".join(text.split())
    if text in ("void", ""):
        return ()
    params = []
    for p in text.split(","):
        m = re.fullmatch(r"(.*?[\s*])([A-Za-z_]\w*)", p.strip())
        if not m:
            raise ValueError(f"cannot parse parameter {p!r}")
        params.append(Param(m.group(2), parse_type(m.group(1))))
    return tuple(params)


def parse_header(text):
    constants: Dict[str, int] = {}
    for name, value in re.findall(r"^\s*#\s*define\s+(FT_[A-Z0-9_]+)[ \t]+([^\n]+)$", text, flags=re.M):
        value = re.sub(r"/\*.*?\*/", "", value).strip()
        v = _eval_int(value, constants)
        if v is not None:
            constants[name] = v
    code = _strip_comments(text)
    code = re.sub(r"^\s*#[^\n]*(\\\n[^\n]*)*", "", code, flags=re.M)  # preprocessor lines

    enums: Dict[str, Dict[str, int]] = {}
    for body, name in re.findall(r"typedef\s+enum\s+\w*\s*\{(.*?)\}\s*(\w+)\s*;", code, flags=re.S):
        values, nxt = {}, 0
        for item in body.split(","):
            item = item.strip()
            if not item:
                continue
            if "=" in item:
                key, expr = (s.strip() for s in item.split("=", 1))
                nxt = _eval_int(expr, {**constants, **values})
            else:
                key = item
            values[key] = nxt
            nxt += 1
        enums[name] = values
        constants.update(values)

    structs: Dict[str, List[Field]] = {}
    for name, body, alias in re.findall(r"typedef\s+struct\s+(\w+)\s*\{(.*?)\}\s*(\w+)\s*;", code, flags=re.S):
        if name != alias:
            raise ValueError(f"struct {name} is typedef'd as {alias}")
        structs[name] = _parse_fields(body, constants)
    opaque = re.findall(r"typedef\s+struct\s+(\w+)\s+\1\s*;", code)

    callbacks = {}
    for ret, name, params in re.findall(r"typedef\s+([\w\s*]+?)\s*\(\s*\*\s*(\w+)\s*\)\s*\(([^)]*)\)\s*;", code):
        callbacks[name] = Function(name, parse_type(ret), _parse_params(params))

    typedefs = dict((new, old) for old, new in
                    re.findall(r"typedef\s+(u?int\d+_t|float|double)\s+(\w+)\s*;", code))

    functions = {}
    for decl in re.findall(r"FT_API\s+([^;{]*?\))\s*;", code, flags=re.S):
        m = re.fullmatch(r"(.*?[\s*])(ft_\w+)\s*\((.*)\)", " ".join(decl.split()))
        if not m:
            raise ValueError(f"cannot parse function declaration {decl!r}")
        fn = Function(m.group(2), parse_type(m.group(1)), _parse_params(m.group(3)))
        functions[fn.name] = fn
    declared = set(re.findall(r"\b(ft_\w+)\s*\(", re.sub(r"typedef[^;]*;", "", code)))
    missed = declared - set(functions)
    if missed:
        raise ValueError(f"functions the parser could not read: {sorted(missed)}")
    return Header(functions, structs, callbacks, constants, opaque, enums, typedefs)


def load_header(path):
    with open(path, encoding="utf-8") as f:
        return parse_header(f.read())
