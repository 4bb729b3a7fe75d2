// node-mavlink (an implementation no one here wrote) against our MAVLink 2 codec.
//
//   node node_mavlink_check.cjs OURS.jsonl THEIRS.jsonl KEYHEX
//
// Reads the frames our encoder wrote (OURS, from `mavlink_vectors write`): every one must pass
// node-mavlink's splitter (start byte, length, CRC with its CRC_EXTRA table), decode with its
// message classes to the field values beside it, and, where signed, match the key by its
// signature check. Then writes the same messages as node-mavlink encodes them, unsigned and
// signed, to THEIRS for `mavlink_vectors read`. Exit status 0 when every frame agrees.
'use strict';
const fs = require('fs');
const path = require('path');
const modules = process.env.INTERCEPTOR_NODE_MODULES || path.join(__dirname, '..', '..', 'tools', 'oracles', 'node_modules');
const mavlink = require(path.join(modules, 'node-mavlink'));
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, MavLinkPacketSignature, minimal, common } = mavlink;
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

function parseAll(buffer) {
  return new Promise((resolve) => {
    const packets = [];
    let crcErrors = 0;
    const splitter = new MavLinkPacketSplitter({}, { onCrcError: () => { crcErrors++; } });
    const reader = splitter.pipe(new MavLinkPacketParser());
    reader.on('data', (p) => packets.push(p));
    reader.on('end', () => resolve({ packets, crcErrors }));
    splitter.end(buffer);
  });
}

function same(a, b) {
  if (typeof a === 'bigint' || typeof b === 'bigint') return BigInt(a) === BigInt(b);
  if (typeof a === 'number' && typeof b === 'number') return a === b || Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(a));
  if (Array.isArray(a) && Array.isArray(b)) return a.length === b.length && a.every((x, i) => same(x, b[i]));
  return a === b;
}

async function main() {
  const [oursPath, theirsPath, keyHex] = process.argv.slice(2);
  const key = Buffer.from(keyHex, 'hex');
  const lines = fs.readFileSync(oursPath, 'utf8').split('\n').filter((l) => l.length > 0).map((l) => JSON.parse(l));
  let failures = 0;
  const ids = new Set();
  for (const line of lines) {
    const clazz = REGISTRY[line.id];
    const why = [];
    if (!clazz) why.push('node-mavlink has no class for id ' + line.id);
    const { packets, crcErrors } = await parseAll(Buffer.from(line.hex, 'hex'));
    if (crcErrors > 0) why.push('CRC refused');
    if (packets.length !== 1) why.push(packets.length + ' packets');
    if (clazz && packets.length === 1) {
      const packet = packets[0];
      if (packet.header.msgid !== line.id) why.push('msgid ' + packet.header.msgid);
      const data = packet.protocol.data(packet.payload, clazz);
      for (const field of clazz.FIELDS) {
        if (!(field.source in line.fields)) { why.push('we lack ' + field.source); continue; }
        const theirs = data[field.name];
        if (!same(theirs, line.fields[field.source]))
          why.push(`${field.source}: ours ${JSON.stringify(line.fields[field.source])}, theirs ${String(theirs)}`);
      }
      const signedHere = packet.signature !== null;
      if (signedHere !== line.signed) why.push('signed flag');
      if (line.signed && !(packet.signature && packet.signature.matches(key))) why.push('signature does not match the key');
      if (line.signed && packet.signature && packet.signature.matches(Buffer.alloc(32, 1))) why.push('signature matches a wrong key');
    }
    if (why.length) { failures++; console.error(`${line.msg}${line.signed ? ' signed' : ''}: ${why.join('; ')}`); }
    ids.add(line.id);
  }
  console.log(`node-mavlink: ${lines.length - failures} of ${lines.length} frames from ${oursPath} agree`);

  // Their encoding of the same messages, for our parser.
  const out = [];
  let seq = 0;
  for (const line of lines) {
    if (line.signed) continue;  // one source line per message and variant; both encodings below
    const clazz = REGISTRY[line.id];
    if (!clazz) continue;
    const msg = new clazz();
    for (const field of clazz.FIELDS) msg[field.name] = line.fields[field.source];
    const plain = new MavLinkProtocolV2(1, 1).serialize(msg, seq++ & 255);
    out.push({ msg: line.msg, id: line.id, signed: false, hex: plain.toString('hex'), fields: line.fields });
    const signer = new MavLinkProtocolV2(1, 1, MavLinkProtocolV2.IFLAG_SIGNED);
    const signedFrame = signer.sign(signer.serialize(msg, seq++ & 255), 7, key, Date.UTC(2026, 0, 1) + seq);
    out.push({ msg: line.msg, id: line.id, signed: true, hex: signedFrame.toString('hex'), fields: line.fields });
  }
  fs.writeFileSync(theirsPath, out.map((o) => JSON.stringify(o)).join('\n') + '\n');
  console.log(`node-mavlink: wrote ${out.length} frames of ${ids.size} messages to ${theirsPath}`);
  process.exit(failures === 0 && lines.length > 0 ? 0 : 1);
}
main().catch((e) => { console.error(e); process.exit(1); });
