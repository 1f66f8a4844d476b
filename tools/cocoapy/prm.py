"""deal.II parameter files (the .prm that cocoa reads and the
<stage>.parameters.prm it writes next to its results)."""
from .errors import CocoaReadError


def read_prm(path):
    """{"Section/Sub/Name": "value"} of a deal.II parameter file: comments
    (#) dropped, runs of blanks inside names collapsed, values as text. An
    'end' without a subsection or a subsection never closed is an error
    naming the file and the line."""
    out, stack = {}, []
    try:
        f = open(path)
    except OSError as e:
        raise CocoaReadError(f"{path}: cannot open ({e.strerror})")
    with f:
        for no, raw in enumerate(f, start=1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            words = line.split()
            if words[0] == "subsection":
                stack.append((" ".join(words[1:]), no))
            elif line == "end":
                if not stack:
                    raise CocoaReadError(f"{path}, line {no}: 'end' without a subsection")
                stack.pop()
            elif words[0] == "set":
                key, eq, value = line[3:].partition("=")
                if not eq:
                    raise CocoaReadError(f"{path}, line {no}: 'set' without '='")
                out["/".join([s for s, _ in stack] + [" ".join(key.split())])] = value.strip()
            elif words[0] != "include":
                raise CocoaReadError(f"{path}, line {no}: cannot read '{line}'")
    if stack:
        raise CocoaReadError(f"{path}: subsection '{stack[-1][0]}' of line {stack[-1][1]} is never closed")
    return out
