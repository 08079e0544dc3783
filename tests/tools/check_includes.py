#!/usr/bin/env python3
"""The include rules of the module layout, checked on the source tree.

    check_includes.py SOURCE_DIR      check the tree; exit 1 listing every violation
    check_includes.py --self-test     check that planted violations are found (exit 0 if so)

The module graph is read from the sources themselves: every lib/<m>/CMakeLists.txt calls
locus_add_module(<m> DEPS a b ...), and tests/CMakeLists.txt calls
locus_add_module_tests(<m> [EXTRA x ...]). The rules:

  1. the module graph has no cycle;
  2. a file of lib/<m>/ (include/ or src/) includes public headers ("locus/<x>/...") only of <m>
     and of the modules below it (the transitive DEPS), never the umbrella "locus/locus.hpp";
  3. a private include ("name.hpp") of lib/<m>/ names a file of lib/<m>/src/ (or of the
     including file's folder); no relative path leaves the module ("../");
  4. apps/, plots/, examples/, tests/, python/ include only public headers that exist, never a
     library's private folder by a relative path; tests/<m>/ uses only what locus_<m>_tests links (<m>,
     the modules below it and its EXTRA modules) and the private headers of <m>;
  5. the header include graph has no cycle.

Each violation is printed as FILE:LINE: what is wrong.
"""
import os
import re
import sys
import tempfile

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
MODULE_RE = re.compile(r'locus_add_module\(\s*(\w+)((?:\s+[^()]*)?)\)', re.S)
TESTS_RE = re.compile(r'locus_add_module_tests\(\s*(\w+)((?:\s+[^()]*)?)\)', re.S)
SOURCE_EXT = ('.cpp', '.hpp', '.h', '.cc')


def parse_keyword_list(text, keyword):
    """The words after KEYWORD up to the next upper-case keyword in a CMake argument list."""
    words = text.split()
    out, on = [], False
    for w in words:
        if re.fullmatch(r'[A-Z_]+', w):
            on = w == keyword
        elif on:
            out.append(w)
    return out


def read_modules(root):
    deps = {}
    lib = os.path.join(root, 'lib')
    for m in sorted(os.listdir(lib)):
        cm = os.path.join(lib, m, 'CMakeLists.txt')
        if not os.path.isfile(cm):
            continue
        text = re.sub(r'#[^\n]*', '', open(cm, encoding='utf-8').read())
        for name, args in MODULE_RE.findall(text):
            deps[name] = parse_keyword_list(args, 'DEPS')
    return deps


def read_test_extras(root):
    extras = {}
    cm = os.path.join(root, 'tests', 'CMakeLists.txt')
    if os.path.isfile(cm):
        text = re.sub(r'#[^\n]*', '', open(cm, encoding='utf-8').read())
        for name, args in TESTS_RE.findall(text):
            extras[name] = parse_keyword_list(args, 'EXTRA')
    return extras


def find_cycle(graph):
    """A cycle of `graph` (node -> iterable of nodes) as a list of nodes, or None."""
    colour = {}
    stack = []

    def visit(n):
        colour[n] = 1
        stack.append(n)
        for d in graph.get(n, ()):
            if colour.get(d) == 1:
                return stack[stack.index(d):] + [d]
            if d not in colour:
                c = visit(d)
                if c:
                    return c
        stack.pop()
        colour[n] = 2
        return None

    for n in sorted(graph):
        if n not in colour:
            c = visit(n)
            if c:
                return c
    return None


def closure(deps, m):
    seen, todo = set(), list(deps.get(m, []))
    while todo:
        d = todo.pop()
        if d not in seen:
            seen.add(d)
            todo.extend(deps.get(d, []))
    return seen


def walk(folder):
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames[:] = sorted(d for d in dirnames if not d.startswith('.'))
        for f in sorted(filenames):
            if f.endswith(SOURCE_EXT):
                yield os.path.join(dirpath, f)


def includes(path):
    with open(path, encoding='utf-8', errors='replace') as f:
        for no, line in enumerate(f, 1):
            m = INCLUDE_RE.match(line)
            if m:
                yield no, m.group(1)


def check(root):
    errors = []
    rel = lambda p: os.path.relpath(p, root)
    deps = read_modules(root)
    if not deps:
        return ['%s: no locus_add_module() found under lib/' % root]
    for m, ds in deps.items():
        for d in ds:
            if d not in deps:
                errors.append('lib/%s/CMakeLists.txt: DEPS names %s, which is not a module' % (m, d))
    cycle = find_cycle(deps)
    if cycle:
        errors.append('lib/*/CMakeLists.txt: the module graph has a cycle: ' + ' -> '.join(cycle))
    public = {}  # "locus/m/x.hpp" -> file
    for m in deps:
        inc = os.path.join(root, 'lib', m, 'include')
        for f in walk(inc):
            public[os.path.relpath(f, inc).replace(os.sep, '/')] = f
            where = os.path.relpath(f, inc).split(os.sep)
            if len(where) < 3 or where[0] != 'locus' or where[1] != m:
                errors.append('%s: a public header of module %s must be under include/locus/%s/'
                              % (rel(f), m, m))
    umbrella = os.path.join(root, 'lib', 'locus', 'include', 'locus', 'locus.hpp')
    if os.path.isfile(umbrella):
        public['locus/locus.hpp'] = umbrella
    # plots is a library of its own outside lib/
    plots_inc = os.path.join(root, 'plots', 'include')
    for f in walk(plots_inc):
        public[os.path.relpath(f, plots_inc).replace(os.sep, '/')] = f

    header_graph = {}

    def resolve(path, name):
        """The file an include names: a public header, else a file beside `path`."""
        if name in public:
            return public[name]
        local = os.path.normpath(os.path.join(os.path.dirname(path), name))
        return local if os.path.isfile(local) else None

    def note_edge(path, target):
        if target and target.endswith(('.hpp', '.h')) and path.endswith(('.hpp', '.h')):
            header_graph.setdefault(path, set()).add(target)

    # Rules 2 and 3: the library.
    for m in deps:
        allowed = closure(deps, m) | {m}
        src = os.path.join(root, 'lib', m, 'src')
        for f in walk(os.path.join(root, 'lib', m)):
            for no, name in includes(f):
                where = '%s:%d' % (rel(f), no)
                if name == 'locus/locus.hpp':
                    errors.append('%s: the umbrella locus/locus.hpp is not for the library\'s own '
                                  'modules' % where)
                    continue
                if name.startswith('locus/'):
                    parts = name.split('/')
                    x = parts[1] if len(parts) > 2 else None
                    if x == 'plots':
                        errors.append('%s: includes %s: the library does not use plots' % (where, name))
                    elif x not in deps:
                        errors.append('%s: includes %s, which is no module\'s header' % (where, name))
                    elif x not in allowed:
                        errors.append('%s: module %s includes %s, but %s is not below %s '
                                      '(its DEPS: %s)' % (where, m, name, x, m,
                                                          ' '.join(deps[m]) or 'none'))
                    elif name not in public:
                        errors.append('%s: includes %s, which does not exist' % (where, name))
                    note_edge(f, public.get(name))
                    continue
                if '..' in name.split('/'):
                    errors.append('%s: relative include %s leaves the module' % (where, name))
                    continue
                target = resolve(f, name)
                if target is None and os.path.isfile(os.path.join(src, name)):
                    target = os.path.join(src, name)
                if target is None:
                    errors.append('%s: private include %s is not a file of lib/%s/src' % (where, name, m))
                note_edge(f, target)

    # Rule 4: the users of the library.
    extras = read_test_extras(root)
    for top in ('apps', 'plots', 'examples', 'tests', 'python'):
        for f in walk(os.path.join(root, top)):
            parts = os.path.relpath(f, root).split(os.sep)
            test_module = parts[1] if top == 'tests' and len(parts) > 2 and parts[1] in extras else None
            if test_module:
                allowed = {test_module} | closure(deps, test_module)
                for e in extras[test_module]:
                    allowed |= {e} | closure(deps, e)
                if test_module == 'locus':
                    allowed = set(deps) | {'locus'}
            for no, name in includes(f):
                where = '%s:%d' % (rel(f), no)
                if 'lib/' in name or name.startswith('../'):
                    if re.search(r'(^|/)lib/', name) or '/src/' in name:
                        errors.append('%s: includes %s: a library\'s private folder by a relative '
                                      'path' % (where, name))
                    continue
                if name.startswith('locus/'):
                    if name not in public:
                        errors.append('%s: includes %s, which is no public header' % (where, name))
                        continue
                    x = name.split('/')[1] if name.count('/') >= 2 else 'locus'
                    if test_module and x != 'plots' and x not in allowed:
                        errors.append('%s: tests/%s includes %s, which locus_%s_tests does not link '
                                      '(add it to EXTRA in tests/CMakeLists.txt or move the test)'
                                      % (where, test_module, name, test_module))
                    note_edge(f, public[name])
                    continue
                target = resolve(f, name)
                if target is None and test_module:
                    private = os.path.join(root, 'lib', test_module, 'src', name)
                    support = os.path.join(root, 'tests', 'support', name)
                    target = private if os.path.isfile(private) else (
                        support if os.path.isfile(support) else None)
                note_edge(f, target)

    # Rule 5: header cycles.
    cycle = find_cycle({k: sorted(v) for k, v in header_graph.items()})
    if cycle:
        errors.append('include cycle: ' + ' -> '.join(rel(c) for c in cycle))
    return errors


def self_test():
    """Plants one violation of each kind in a copy-sized synthetic tree; each must be reported."""
    def tree(files):
        d = tempfile.mkdtemp(prefix='check_includes_')
        for path, text in files.items():
            full = os.path.join(d, path)
            os.makedirs(os.path.dirname(full), exist_ok=True)
            with open(full, 'w', encoding='utf-8') as f:
                f.write(text)
        return d

    base = {
        'lib/a/CMakeLists.txt': 'locus_add_module(a)\n',
        'lib/b/CMakeLists.txt': 'locus_add_module(b DEPS a)\n',
        'lib/a/include/locus/a/a.hpp': '#pragma once\n',
        'lib/b/include/locus/b/b.hpp': '#pragma once\n#include "locus/a/a.hpp"\n',
        'lib/b/src/b.cpp': '#include "locus/b/b.hpp"\n#include "detail.hpp"\n',
        'lib/b/src/detail.hpp': '#pragma once\n',
        'tests/CMakeLists.txt': 'locus_add_module_tests(a)\n',
        'tests/a/a_test.cpp': '#include "locus/a/a.hpp"\n',
    }
    cases = {
        'clean tree': ({}, None),
        'upward include': ({'lib/a/src/a.cpp': '// x\n#include "locus/b/b.hpp"\n'},
                           'lib/a/src/a.cpp:2: module a includes locus/b/b.hpp'),
        'module cycle': ({'lib/a/CMakeLists.txt': 'locus_add_module(a DEPS b)\n'},
                         'module graph has a cycle'),
        'header cycle': ({'lib/b/src/detail.hpp': '#pragma once\n#include "other.hpp"\n',
                          'lib/b/src/other.hpp': '#pragma once\n#include "detail.hpp"\n'},
                         'include cycle: lib/b/src/'),
        'private include across modules': ({'lib/a/src/a.cpp': '#include "../../b/src/detail.hpp"\n'},
                                           'leaves the module'),
        'test beyond its links': ({'tests/a/b_test.cpp': '#include "locus/b/b.hpp"\n'},
                                  'tests/a/b_test.cpp:1: tests/a includes locus/b/b.hpp'),
        'missing header': ({'lib/b/src/c.cpp': '#include "locus/a/missing.hpp"\n'},
                           'locus/a/missing.hpp, which does not exist'),
    }
    failed = 0
    for title, (extra, expected) in cases.items():
        files = dict(base)
        files.update(extra)
        errors = check(tree(files))
        ok = (not errors) if expected is None else any(expected in e for e in errors)
        print('%s: %s%s' % ('ok' if ok else 'FAILED', title,
                            '' if ok else ' (got: %s)' % '; '.join(errors) or 'nothing'))
        failed += not ok
    return 1 if failed else 0


def main(argv):
    if len(argv) == 2 and argv[1] == '--self-test':
        return self_test()
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    errors = check(os.path.abspath(argv[1]))
    for e in errors:
        print(e)
    deps = read_modules(os.path.abspath(argv[1]))
    print('check_includes: %d modules, %d violation%s' % (len(deps), len(errors),
                                                           '' if len(errors) == 1 else 's'))
    return 1 if errors else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
