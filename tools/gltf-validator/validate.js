#!/usr/bin/env node
// Validates a .gltf/.glb with the Khronos glTF validator and prints its report as JSON.
// Exit 0 when the report has no errors and no warnings, 1 otherwise, 2 on a usage problem.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

const file = process.argv[2];
if (!file) {
  console.error('usage: validate.js FILE.glb');
  process.exit(2);
}
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, {uri: path.basename(file), maxIssues: 100})
  .then((report) => {
    console.log(JSON.stringify(report, null, 2));
    const issues = report.issues;
    process.exit(issues.numErrors === 0 && issues.numWarnings === 0 ? 0 : 1);
  })
  .catch((error) => {
    console.error('validate.js: ' + error);
    process.exit(2);
  });
