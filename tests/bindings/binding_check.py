"""Compares the Python and C# bindings with the model of include/facetrack.h.

python_problems() introspects the ctypes layer (facetrack._native: Structures,
CFUNCTYPEs, PROTOTYPES, constants); csharp_problems() reads the C# sources
(structs, delegates, DllImport externs, consts). Each returns a list of
human-readable problems; empty means the binding mirrors the header.
"""
import ctypes
import re

import header_model

# ----------------------------------------------------------------- python
_CTYPES_NAMES = {}
for _name in ("int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64"):
    _CTYPES_NAMES.setdefault(getattr(ctypes, "c_" + _name), _name + "_t")
_CTYPES_NAMES.setdefault(ctypes.c_float, "float")
_CTYPES_NAMES.setdefault(ctypes.c_double, "double")
_CTYPES_NAMES.setdefault(ctypes.c_char, "char")


def _c_scalar(base, header, ctypes_spelling=True):
    base = header.typedefs.get(base, base)
    if base == "size_t" and ctypes_spelling:  # ctypes spells it as the fixed-size integer of the same width
        return _CTYPES_NAMES[ctypes.c_size_t]
    return base


def describe_c(ctype, dims, header):
    """Canonical text of a C type as ctypes can express it ("float[68][2]", "ft_frame*")."""
    if ctype.base in header.callbacks and ctype.pointers == 0:
        return describe_c_callback(header.callbacks[ctype.base], header)
    base = _c_scalar(ctype.base, header)
    if ctype.pointers:
        if base in ("char", "void") and ctype.pointers == 1:
            return base + "*"
        return base + "*" * ctype.pointers
    return base + "".join(f"[{d}]" for d in dims)


def describe_c_callback(fn, header):
    params = ", ".join(describe_c(p.type, (), header) for p in fn.params)
    return f"fn({describe_c(fn.result, (), header)}; {params})"


def describe_ctypes(t):
    if t is None:
        return "void"
    if t is ctypes.c_char_p:
        return "char*"
    if t is ctypes.c_void_p:
        return "void*"
    if t in _CTYPES_NAMES:
        return _CTYPES_NAMES[t]
    if isinstance(t, type) and issubclass(t, ctypes.Array):
        dims, inner = [], t
        while isinstance(inner, type) and issubclass(inner, ctypes.Array):
            dims.append(inner._length_)
            inner = inner._type_
        return describe_ctypes(inner) + "".join(f"[{d}]" for d in dims)
    if isinstance(t, type) and issubclass(t, ctypes._Pointer):
        return describe_ctypes(t._type_) + "*"
    if isinstance(t, type) and issubclass(t, ctypes.Structure):
        return t.__name__
    if hasattr(t, "_argtypes_") and hasattr(t, "_restype_"):
        params = ", ".join(describe_ctypes(a) for a in t._argtypes_)
        return f"fn({describe_ctypes(t._restype_)}; {params})"
    return f"<{t!r}>"


def python_problems(header, native):
    problems = []
    for name, fields in header.structs.items():
        cls = getattr(native, name, None)
        if cls is None:
            problems.append(f"python: struct {name} is missing")
            continue
        want = [(f.name, describe_c(f.type, f.dims, header)) for f in fields]
        problems += _compare_fields(f"python: {name}", want, [(f, describe_ctypes(t)) for f, t in cls._fields_])
    for name in header.opaque:
        if getattr(native, name, None) is None:
            problems.append(f"python: opaque handle type {name} is missing")
    for name, fn in header.callbacks.items():
        cb = getattr(native, name, None)
        want = describe_c_callback(fn, header)
        if cb is None:
            problems.append(f"python: callback type {name} is missing")
        elif describe_ctypes(cb) != want:
            problems.append(f"python: callback {name} is {describe_ctypes(cb)}, header says {want}")
    for name, fn in header.functions.items():
        if name not in native.PROTOTYPES:
            problems.append(f"python: function {name} is missing from PROTOTYPES")
            continue
        restype, argtypes = native.PROTOTYPES[name]
        want = [describe_c(p.type, (), header) for p in fn.params]
        have = [describe_ctypes(a) for a in argtypes]
        if describe_ctypes(restype) != describe_c(fn.result, (), header):
            problems.append(f"python: {name} returns {describe_ctypes(restype)}, header says "
                            f"{describe_c(fn.result, (), header)}")
        if want != have:
            problems.append(f"python: {name} takes ({', '.join(have)}), header says ({', '.join(want)})")
    for name in set(native.PROTOTYPES) - set(header.functions):
        problems.append(f"python: PROTOTYPES has {name}, which the header does not declare")
    problems += _constant_problems("python", header, {k: getattr(native, k) for k in dir(native)
                                                      if k.startswith("FT_") and isinstance(getattr(native, k), int)})
    ids = getattr(native, "STRUCT_IDS", {})
    problems += _struct_id_problems("python", header, {k: v.__name__ for k, v in ids.items()})
    return problems


def _compare_fields(where, want, have):
    """want, have: [(field name, canonical type)] in header / binding order."""
    problems = []
    if [n for n, _ in want] != [n for n, _ in have]:
        problems.append(f"{where}: fields are {[n for n, _ in have]}, header has {[n for n, _ in want]}")
    for (wn, wt), (hn, ht) in zip(want, have):
        if wn == hn and wt != ht:
            problems.append(f"{where}.{wn}: binding type {ht}, header type {wt}")
    return problems


def _constant_problems(lang, header, have):
    problems = []
    for name, value in header.constants.items():
        if name not in have:
            problems.append(f"{lang}: constant {name} is missing")
        elif have[name] != value:
            problems.append(f"{lang}: {name} = {have[name]}, header says {value}")
    return problems


def _struct_id_problems(lang, header, ids):
    """Every public struct must have an FT_STRUCT_* id, and the binding must check it."""
    problems = []
    id_enum = header.enums.get("ft_struct_id", {})
    for struct in header.structs:
        id_name = "FT_STRUCT_" + struct[len("ft_"):].upper()
        if id_name not in id_enum:
            problems.append(f"header: {struct} has no {id_name} in ft_struct_id")
        elif ids.get(id_enum[id_name]) != struct:
            problems.append(f"{lang}: the load-time size check does not map {id_name} to {struct}")
    return problems


# ------------------------------------------------------------------ C#
_CS_SCALARS = {"uint": "uint32_t", "int": "int32_t", "long": "int64_t", "ulong": "uint64_t",
               "ushort": "uint16_t", "short": "int16_t", "byte": "uint8_t", "sbyte": "int8_t",
               "float": "float", "double": "double", "UIntPtr": "size_t", "void": "void"}
_HANDLES = {"TrackerHandle": "ft_tracker", "MouseHandle": "ft_mouse"}


def _strip_cs_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def parse_csharp(sources):
    text = _strip_cs_comments("\n".join(sources))
    structs = {}
    for name, body in re.findall(r"\[StructLayout\(LayoutKind\.Sequential[^\]]*\)\]\s*public\s+(?:unsafe\s+)?"
                                 r"struct\s+(\w+)\s*\{(.*?)\n\s*\}", text, flags=re.S):
        fields = []
        for attrs, ctype, fname in re.findall(r"((?:\[[^\]]*\]\s*)*)public\s+(?:fixed\s+)?([\w\[\]]+)\s+(\w+)"
                                              r"(?:\s*\[\s*\d+\s*\])?\s*;", body):
            size = re.search(r"SizeConst\s*=\s*(\d+)", attrs)
            fixed = re.search(rf"\b{fname}\s*\[\s*(\d+)\s*\]", body)
            length = int(size.group(1)) if size else int(fixed.group(1)) if fixed else None
            fields.append((fname, ctype.replace("[]", ""), length))
        structs[name] = fields
    delegates = {name: (ret, _cs_params(params)) for ret, name, params in
                 re.findall(r"public\s+delegate\s+(\w+)\s+(\w+)\s*\(([^)]*)\)\s*;", text)}
    externs = {}
    for ret, name, params in re.findall(r"static\s+extern\s+(\w+)\s+(ft_\w+)\s*\(([^)]*)\)\s*;", text):
        externs.setdefault(name, []).append((ret, _cs_params(params)))
    consts = {name: int(value) for name, value in
              re.findall(r"public\s+const\s+int\s+(FT_\w+)\s*=\s*(-?\d+)\s*;", text)}
    struct_ids = dict(re.findall(r"NativeMethods\.(FT_STRUCT_\w+)\s*,\s*typeof\((\w+)\)", text))
    return structs, delegates, externs, consts, struct_ids


def _cs_params(text):
    params = []
    for p in filter(None, (s.strip() for s in " ".join(text.split()).split(","))):
        p = re.sub(r"\[[^\]]*\]\s*", "", p)
        words = p.split()
        modifier = words[0] if words[0] in ("ref", "out", "in") else ""
        ctype = words[1] if modifier else words[0]
        params.append((modifier, ctype))
    return params


def _cs_field_type(ctype, length):
    if ctype == "IntPtr":
        return "pointer"
    base = _CS_SCALARS.get(ctype, ctype)
    return base + (f"[{length}]" if length else "")


def _c_field_for_cs(field, header):
    if field.type.pointers:
        return "pointer"
    base = _c_scalar(field.type.base, header, False)
    if base == "char":
        base = "uint8_t"  # C# has no char of one byte: byte[]
    total = 1
    for d in field.dims:
        total *= d
    return base + (f"[{total}]" if field.dims else "")


def _cs_param_ok(modifier, cstype, ctype, header, delegates):
    """Whether one C# parameter can stand for one C parameter."""
    if ctype.base in header.callbacks and ctype.pointers == 0:
        return modifier == "" and cstype == ctype.base and cstype in delegates
    if ctype.pointers == 0:
        return modifier == "" and _CS_SCALARS.get(cstype) == _c_scalar(ctype.base, header, False)
    if ctype.pointers == 2:
        target = _HANDLES.get(cstype)
        return modifier in ("out", "ref") and (cstype == "IntPtr" or target == ctype.base)
    if cstype == "IntPtr" and modifier == "":
        return True
    if ctype.pointers == 1 and not ctype.const and cstype in _CS_SCALARS and ctype.base not in header.structs:
        # an output scalar (int32_t *out_id): out / ref of the same width
        return modifier in ("out", "ref") and _CS_SCALARS[cstype] == _c_scalar(ctype.base, header, False)
    if ctype.base in header.opaque:
        return modifier == "" and _HANDLES.get(cstype) == ctype.base
    if ctype.base == "char":
        return modifier == "" and cstype == "string" and ctype.const
    if ctype.base in header.structs:
        return modifier in ("ref", "out", "in") and cstype == ctype.base
    return False


def _cs_result_ok(cstype, ctype, header):
    if ctype.pointers:
        return cstype == "IntPtr"  # never string: the marshaller would free library memory
    return _CS_SCALARS.get(cstype) == _c_scalar(ctype.base, header, False)


def csharp_problems(header, sources):
    structs, delegates, externs, consts, struct_ids = parse_csharp(sources)
    problems = []
    for name, fields in header.structs.items():
        if name not in structs:
            problems.append(f"csharp: struct {name} is missing")
            continue
        want = [(f.name, _c_field_for_cs(f, header)) for f in fields]
        have = [(n, _cs_field_type(t, length)) for n, t, length in structs[name]]
        problems += _compare_fields(f"csharp: {name}", want, have)
    for name, fn in header.callbacks.items():
        if name not in delegates:
            problems.append(f"csharp: delegate {name} is missing")
            continue
        ret, params = delegates[name]
        if not _cs_result_ok(ret, fn.result, header) or len(params) != len(fn.params) or not all(
                _cs_param_ok(m, t, p.type, header, delegates) for (m, t), p in zip(params, fn.params)):
            problems.append(f"csharp: delegate {name}{params} does not match the header")
    for name, fn in header.functions.items():
        if name not in externs:
            problems.append(f"csharp: function {name} has no DllImport")
            continue
        for ret, params in externs[name]:
            shown = ", ".join((m + " " + t).strip() for m, t in params)
            if not _cs_result_ok(ret, fn.result, header):
                problems.append(f"csharp: {name} returns {ret}, header says {fn.result}")
            if len(params) != len(fn.params):
                problems.append(f"csharp: {name}({shown}) has {len(params)} parameters, header {len(fn.params)}")
                continue
            for (m, t), p in zip(params, fn.params):
                if not _cs_param_ok(m, t, p.type, header, delegates):
                    problems.append(f"csharp: {name}({shown}): '{(m + ' ' + t).strip()}' cannot pass "
                                    f"C parameter '{p.type} {p.name}'")
    for name in set(externs) - set(header.functions):
        problems.append(f"csharp: DllImport {name} is not declared in the header")
    problems += _constant_problems("csharp", header, consts)
    ids = {header.enums.get("ft_struct_id", {}).get(k): v for k, v in struct_ids.items()}
    problems += _struct_id_problems("csharp", header, ids)
    return problems
