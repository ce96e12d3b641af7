"""Wrap code lines over 120 characters in the notebooks' code cells, each cell's AST proven unchanged.

Three rewrites, each kept only when the cell parses to the same AST as before: a trailing comment moved to its own
line above the code; a break after a comma inside brackets (the shallowest that leaves the head within the limit,
aligned under the bracket, brackets opened on earlier lines included; never inside an f-string, a comprehension or a
`for` statement's targets); and a one-line string (an f-string too, outside its {fields}) split at a space into two
adjacent literals, which the parser joins back into the same constant (a bare string, a docstring, gets parentheses).
A line is rewrapped only where every piece of it then fits; what it cannot wrap it leaves for a person. Triple-quoted
strings are never touched. Cells with IPython magics are skipped.
Run: .venv/bin/python scripts/wrap_long_lines.py nbs/*.ipynb && nbdev-export && nbdev-clean
"""
import ast, io, json, re, sys, tokenize
LIMIT = 120

def trailing_comment(line, toks):
    "Move a trailing comment above the code (same indent), if the code alone fits."
    toks = [t for t in toks if t.start[0] == toks[-1].end[0]]
    com = [t for t in toks if t.type == tokenize.COMMENT]
    code = [t for t in toks if t.type not in (tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT)]
    if not com or not code: return None
    c = com[-1]
    head = line[:c.start[1]].rstrip()
    if len(head) > LIMIT or c.start[0] != code[-1].end[0]: return None
    ind = line[:len(line) - len(line.lstrip())]
    if len(ind + c.string) > LIMIT: return None
    return [ind + c.string, head]

def code_tokens(toks):
    "(index, token, open brackets' indices) for each token outside f-strings, brackets excluded."
    stack, fdepth = [], 0
    for k, t in enumerate(toks):
        if t.type == tokenize.FSTRING_START: fdepth += 1
        elif t.type == tokenize.FSTRING_END: fdepth -= 1
        elif fdepth: continue
        elif t.type == tokenize.OP and t.string in '([{': stack.append(k)
        elif t.type == tokenize.OP and t.string in ')]}':
            if stack: stack.pop()
        else: yield k, t, stack

def for_target_end(line, toks) -> int:
    "Where a `for` statement's target list ends (its `in`), -1 if the line is no `for` statement."
    if not line.lstrip().startswith(('for ', 'async for ')): return -1
    toks = [t for t in toks if t.start[0] == toks[-1].end[0]]
    for k, t, stack in code_tokens(toks):
        if t.type == tokenize.NAME and t.string == 'in' and not stack: return t.start[1]
    return -1

def split_at_comma(line, toks):
    "Break inside brackets after a comma: the shallowest that leaves the head within the limit, never in an f-string, a comprehension or a for-target."
    comp = {stack[-1] for k, t, stack in code_tokens(toks) if t.type == tokenize.NAME and t.string == 'for' and stack}
    target_end, cands = for_target_end(line, toks), []
    lineno = toks[-1].end[0]
    for k, t, stack in code_tokens(toks):
        if t.start[0] != lineno: continue
        if not (t.type == tokenize.OP and t.string == ',' and stack and t.end[1] <= LIMIT - 1): continue
        if any(b in comp for b in stack) or t.start[1] < target_end: continue
        rest = line[t.end[1]:].strip()
        if rest and not rest.startswith('#'):
            cands.append((len(stack), -t.end[1], t.end[1], toks[stack[-1]].start[1] + 1))
    if not cands: return None
    _, _, cut, col = min(cands)
    head, tail = line[:cut].rstrip(), line[cut:].strip()
    ind = ' ' * col
    if len(ind) > 70: return None
    return [head, ind + tail]

QUOTE = re.compile(r"([rRbBuUfF]*)('|\")")

def string_spans(toks, lineno):
    "(start, end, open brackets before it) of each string on line `lineno` that lies on it whole (an f-string whole)."
    out, depth, brackets, start = [], 0, 0, None
    for t in toks:
        if t.type == tokenize.FSTRING_START:
            if depth == 0: start = t.start
            depth += 1
        elif t.type == tokenize.FSTRING_END:
            depth -= 1
            if depth == 0 and start[0] == lineno == t.end[0]: out.append((start[1], t.end[1], brackets))
        elif depth: continue
        elif t.type == tokenize.STRING and t.start[0] == lineno == t.end[0]: out.append((t.start[1], t.end[1], brackets))
        elif t.type == tokenize.OP and t.string in '([{': brackets += 1
        elif t.type == tokenize.OP and t.string in ')]}': brackets -= 1
    return out

def literal_spaces(text, is_f):
    "Offsets in a string's source just after a space of its literal text (in an f-string: outside its {fields})."
    depth, k, out = 0, 0, []
    while k < len(text):
        ch = text[k]
        if is_f and ch in '{}' and text[k:k + 2] in ('{{', '}}') and depth == 0: k += 2
        elif is_f and ch == '{': depth, k = depth + 1, k + 1
        elif is_f and ch == '}': depth, k = depth - 1, k + 1
        elif ch == '\\': k += 2
        else:
            if ch == ' ' and depth == 0: out.append(k + 1)
            k += 1
    return out

def unf(piece, n_pre):
    "An f-string literal without a `{`, as a plain one (its prefix's f dropped)."
    pre = piece[:n_pre]
    if 'f' not in pre.lower() or '{' in piece: return piece
    return pre.replace('f', '').replace('F', '') + piece[n_pre:]

def split_string(line, toks):
    "Split a one-line string that crosses the limit at a space into two adjacent literals (the parser joins them again)."
    for s0, s1, brackets in string_spans(toks, toks[-1].end[0]):
        if not s0 < LIMIT < s1 or LIMIT - s0 < 40: continue
        m = QUOTE.match(line, s0)
        if not m or line.startswith(m.group(2) * 3, m.end(1)): continue
        pre, q = m.group(1), m.group(2)
        shift = 0 if brackets else 1
        body0 = m.end()
        cuts = [body0 + c for c in literal_spaces(line[body0:s1 - len(q)], 'f' in pre.lower())]
        cuts = [c for c in cuts if c - body0 >= 10 and c < s1 - len(q) and c + len(q) + shift <= LIMIT]
        if not cuts: continue
        # not a scrap of a word left for the last line, where a longer one can be had
        cut, ind = ([c for c in cuts if s1 - c >= 20] or cuts)[-1], ' ' * (s0 + shift)
        head, tail = line[s0:cut] + q, pre + q + line[cut:s1]
        # a piece without a {field} need not be an f-string
        head, tail = (unf(x, len(pre)) for x in (head, tail))
        if brackets: return [line[:s0] + head, ind + tail + line[s1:]]
        return [line[:s0] + '(' + head, ind + tail + ')' + line[s1:]]
    return None

def line_tokens(code, lineno):
    "The cell's tokens up to the end of line `lineno` (brackets opened on earlier lines stay open)."
    toks = list(tokenize.generate_tokens(io.StringIO(code).readline))
    if not any(t.start[0] == lineno and t.end[0] == lineno for t in toks): return []
    return [t for t in toks if t.end[0] <= lineno]

def wrap_line(lines, i):
    "Lines i.. rewrapped until every piece of line i fits, or None where some piece cannot be made to fit."
    end = i + 1
    while True:
        k = next((j for j in range(i, end) if len(lines[j]) > LIMIT), None)
        if k is None: return lines
        try: toks = line_tokens('\n'.join(lines), k + 1)
        except (tokenize.TokenError, IndentationError, SyntaxError): return None
        # a line inside a multi-line token (a docstring) is left alone
        new = (trailing_comment(lines[k], toks) or split_at_comma(lines[k], toks) or split_string(lines[k], toks)) if toks else None
        if not new: return None
        lines, end = lines[:k] + new + lines[k + 1:], end + len(new) - 1

def fix_cell(code):
    "The cell with each long line wrapped where all its pieces fit and the AST stays the same; and how many."
    try: before = ast.dump(ast.parse(code))
    except SyntaxError: return code, 0
    lines, n, i = code.split('\n'), 0, 0
    while i < len(lines):
        if len(lines[i]) > LIMIT and (cand := wrap_line(lines, i)) is not None:
            try: ok = ast.dump(ast.parse('\n'.join(cand))) == before
            except SyntaxError: ok = False
            if ok: lines, n = cand, n + 1
        i += 1
    return '\n'.join(lines), n

def load(p): return json.load(open(p))
def save(nb, p): open(p, "w").write(json.dumps(nb, indent=1, ensure_ascii=False) + "\n")
def src(c): return "".join(c["source"])

def set_src(c, s):
    lines = s.split("\n")
    c["source"] = [l + "\n" for l in lines[:-1]] + ([lines[-1]] if lines[-1] else [])

if __name__ == '__main__':
    total = 0
    for p in sys.argv[1:]:
        nb = load(p)
        k = 0
        for c in nb['cells']:
            if c['cell_type'] != 'code': continue
            s = src(c)
            if any(l.lstrip().startswith(('%', '!')) for l in s.split('\n')): continue
            new, n = fix_cell(s)
            if n:
                set_src(c, new)
                k += n
        if k: save(nb, p)
        total += k
        print(p, k)
    print('edits', total)
