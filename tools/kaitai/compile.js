#!/usr/bin/env node
// Compile a .ksy spec with the Kaitai Struct compiler's JavaScript build.
//
//   node tools/kaitai/compile.js [--target LANG] SPEC|- OUTDIR
//
// SPEC is a .ksy file (YAML; JSON is YAML too), "-" reads it from stdin.
// Every generated file is written into OUTDIR and its name printed, one a
// line. LANG defaults to python. Exit 1 with the compiler's message when the
// spec does not compile.
"use strict";

const fs = require("fs");
const path = require("path");
const yaml = require("js-yaml");
const compiler = require("kaitai-struct-compiler");

function usage(message) {
  process.stderr.write(`${message}\nusage: compile.js [--target LANG] SPEC|- OUTDIR\n`);
  process.exit(2);
}

function parseArgs(argv) {
  let target = "python";
  const rest = [];
  for (let i = 0; i < argv.length; i++) {
    if (argv[i] === "--target") {
      target = argv[++i];
      if (!target) usage("--target needs a language");
    } else {
      rest.push(argv[i]);
    }
  }
  if (rest.length !== 2) usage("expected SPEC and OUTDIR");
  if (!compiler.languages.includes(target)) {
    usage(`unknown target ${target}; known: ${compiler.languages.join(", ")}`);
  }
  return { target, spec: rest[0], outdir: rest[1] };
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const text = fs.readFileSync(args.spec === "-" ? 0 : args.spec, "utf8");
  const spec = yaml.load(text);
  // No importer: the RTM spec imports nothing.
  const files = await compiler.compile(args.target, spec, null, false);
  fs.mkdirSync(args.outdir, { recursive: true });
  for (const [name, content] of Object.entries(files)) {
    fs.writeFileSync(path.join(args.outdir, name), content);
    process.stdout.write(`${name}\n`);
  }
}

main().catch((err) => {
  // The compiler rejects with its own error objects (or arrays of them); show their text.
  const detail = Array.isArray(err) ? err.map(String).join("\n") : String(err && err.stack ? err.message : err);
  process.stderr.write(`kaitai-struct-compiler: ${detail}\n`);
  process.exit(1);
});
