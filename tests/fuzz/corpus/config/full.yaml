dataset: {path: a.csv, columns: {gx: ax}, axes: [-y, x, z]}
reference: {gravity: 9.81, field_nT: 48000, dip_deg: 55, declination_deg: 3}
model: {plugin: polynomial, options: {order: 3}, temperature: {order: 1}, fixed: [Qr6, gravity], weak_limits: {scale: 0.02}}
solver: {plugin: ipopt, bounds: {Qr4: [-1, 1]}}
objective: {loss: {kind: huber, scale: 2}}
evaluation: {holdout: {fraction: 0.2, seed: 3}}
tool: {serial: X}
