// Validates .glb files with the Khronos glTF validator; exits 1 on any error.
//   node scripts/validate_gltf.js FILE.glb...   (NODE_PATH must reach gltf-validator)
const validator = require('gltf-validator');
const fs = require('fs');
(async () => {
  let errors = 0;
  for (const file of process.argv.slice(2)) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)));
    const n = report.issues.numErrors;
    console.log(`gltf-validator: ${file}: ${n} errors, ${report.issues.numWarnings} warnings`);
    for (const m of report.issues.messages.filter((m) => m.severity === 0)) console.log(`  ${m.code} ${m.pointer || ''}: ${m.message}`);
    errors += n;
  }
  process.exit(errors ? 1 : 0);
})();
