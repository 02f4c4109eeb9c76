#!/usr/bin/env node
// Validates one glTF / GLB file with the Khronos glTF-Validator (npm package gltf-validator,
// installed with `npm install --prefix tools`). Prints one line: "errors N warnings N FILE",
// then each error's code, message and pointer; exits 0 when there are no errors, 1 when
// there are, 2 when the file cannot be read or validated.
const fs = require('fs');
const path = require('path');
const validator = require(path.join(__dirname, 'node_modules', 'gltf-validator'));

const file = process.argv[2];
if (!file) {
  console.error('usage: validate-gltf.js FILE.gltf|FILE.glb');
  process.exit(2);
}
let bytes;
try {
  bytes = fs.readFileSync(file);
} catch (e) {
  console.error(file + ': ' + e.message);
  process.exit(2);
}
validator.validateBytes(new Uint8Array(bytes), {
  uri: path.basename(file),
  maxIssues: 100,
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) => err ? reject(err.toString()) : resolve(data));
  }),
}).then((report) => {
  const n = report.issues.numErrors, w = report.issues.numWarnings;
  console.log('errors ' + n + ' warnings ' + w + ' ' + file);
  for (const m of report.issues.messages)
    if (m.severity === 0) console.log('  ' + m.code + ': ' + m.message + ' at ' + m.pointer);
  process.exit(n === 0 ? 0 : 1);
}, (err) => {
  console.error(file + ': ' + err);
  process.exit(2);
});
