// Validates glTF / GLB files with the Khronos glTF validator and prints each JSON report.
//
//   npm install --prefix formats/tools/gltf_validator      (once: installs gltf-validator here)
//   node formats/tools/gltf_validator/validate.js face.glb [more.glb ...]
//
// Prints a JSON array with the validator's report for each file, in the order given.
// Exit status: 0 when no file has errors, 1 when some file has errors, 2 when a file could not be
// read or the validator could not run. Warnings and infos do not fail.
'use strict';

const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed; run: npm install --prefix ' + __dirname);
  process.exit(2);
}

async function main(files) {
  if (files.length === 0) {
    console.error('usage: node validate.js FILE.glb [FILE.glb ...]');
    return 2;
  }
  let status = 0;
  const reports = [];
  for (const file of files) {
    let bytes;
    try {
      bytes = new Uint8Array(fs.readFileSync(file));
    } catch (e) {
      console.error('cannot read ' + file + ': ' + e.message);
      return 2;
    }
    const report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0,  // report every issue
      writeTimestamp: false,
    });
    reports.push(report);
    if (report.issues.numErrors > 0) status = 1;
  }
  console.log(JSON.stringify(reports, null, 2));
  return status;
}

main(process.argv.slice(2)).then(
  (code) => process.exit(code),
  (error) => {
    console.error('validation failed: ' + error);
    process.exit(2);
  });
