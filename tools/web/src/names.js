// Names a clinician reads, for the model's identifiers (which stay visible next to them, since the
// API, plan files and command line use the identifiers).

const MUSCLES = {
  glut_med1: 'Gluteus medius (anterior)', glut_med2: 'Gluteus medius (middle)', glut_med3: 'Gluteus medius (posterior)',
  glut_min1: 'Gluteus minimus (anterior)', glut_min2: 'Gluteus minimus (middle)', glut_min3: 'Gluteus minimus (posterior)',
  semimem: 'Semimembranosus', semiten: 'Semitendinosus', bifemlh: 'Biceps femoris, long head',
  bifemsh: 'Biceps femoris, short head', sar: 'Sartorius', add_long: 'Adductor longus', add_brev: 'Adductor brevis',
  add_mag1: 'Adductor magnus (superior)', add_mag2: 'Adductor magnus (middle)', add_mag3: 'Adductor magnus (inferior)',
  tfl: 'Tensor fasciae latae', pect: 'Pectineus', grac: 'Gracilis', glut_max1: 'Gluteus maximus (superior)',
  glut_max2: 'Gluteus maximus (middle)', glut_max3: 'Gluteus maximus (inferior)', iliacus: 'Iliacus', psoas: 'Psoas',
  quad_fem: 'Quadratus femoris', gem: 'Gemelli', peri: 'Piriformis', rect_fem: 'Rectus femoris',
  vas_med: 'Vastus medialis', vas_int: 'Vastus intermedius', vas_lat: 'Vastus lateralis',
  med_gas: 'Gastrocnemius, medial head', lat_gas: 'Gastrocnemius, lateral head', soleus: 'Soleus',
  tib_post: 'Tibialis posterior', flex_dig: 'Flexor digitorum longus', flex_hal: 'Flexor hallucis longus',
  tib_ant: 'Tibialis anterior', per_brev: 'Peroneus brevis', per_long: 'Peroneus longus', per_tert: 'Peroneus tertius',
  ext_dig: 'Extensor digitorum longus', ext_hal: 'Extensor hallucis longus',
};

// Label and the sign convention a person needs to read the number (OpenSim's signs).
const COORDINATES = {
  hip_flexion: ['Hip flexion', 'flexion +'],
  hip_adduction: ['Hip adduction', 'adduction +'],
  hip_rotation: ['Hip rotation', 'internal +'],
  knee_angle: ['Knee angle', 'flexion −'],
  ankle_angle: ['Ankle angle', 'dorsiflexion +'],
  subtalar_angle: ['Subtalar angle', 'inversion +'],
  mtp_angle: ['MTP angle', 'extension +'],
};

function stripSide(name) {
  const m = /^(.*)_([rl])$/.exec(name);
  return m ? [m[1], m[2] === 'r' ? 'right' : 'left'] : [name, ''];
}

function humanize(s) {
  const t = s.replace(/_/g, ' ').trim();
  return t.charAt(0).toUpperCase() + t.slice(1);
}

export function muscleLabel(name) {
  const [base] = stripSide(name);
  return MUSCLES[base] ?? humanize(base);
}

export function coordinateLabel(name) {
  const [base] = stripSide(name);
  return COORDINATES[base]?.[0] ?? humanize(base);
}

export function coordinateSign(name) {
  const [base] = stripSide(name);
  return COORDINATES[base]?.[1] ?? '';
}

export function groupLabel(name) {
  return humanize(name);
}

export function unitLabel(unit) {
  return unit === 'deg' ? '°' : unit === 'm' ? 'mm' : unit;
}
