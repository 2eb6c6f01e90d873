# incal batch configs/batch.yaml
# Fits the small committed fleet data/fleet/ (eight tools, 96 stations each)
# with configs/fit.yaml: one output folder per tool, then summary.csv,
# summary.json and outliers.csv (tool MWD-106 has an odd magnetometer bias).
# Paths are relative to this file; docs/batch.md describes every key.
base: fit.yaml                # the fit config every dataset is fitted with
datasets:
  manifest: ../data/fleet/manifest.csv   # path,serial,field_nT,dip_deg,... per dataset
  # glob: ../data/fleet/MWD-*.csv        # or every file a pattern matches (*.csv would take manifest.csv too)
  # list: [../data/fleet/MWD-101.csv]    # or a list
outliers:
  threshold: 3.5              # robust z-score beyond which a tool is named
output:
  dir: ../out/batch           # or --out DIR
