// Bundles the viewer (src/viewer.js) with three.js into one classic script (an IIFE, ASCII only,
// minified), which CMake embeds into the dvr binary (viewer/CMakeLists.txt).
// Usage: node build.mjs OUT.js
import { build } from 'esbuild';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUT.js');
  process.exit(2);
}
await build({
  entryPoints: [path.join(here, 'src', 'viewer.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  charset: 'ascii',
  legalComments: 'eof',
  target: 'es2020',
  outfile: out,
  logLevel: 'warning',
});
