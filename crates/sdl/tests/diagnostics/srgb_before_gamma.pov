// sRGB colours are converted with assumed_gamma, so POV-Ray 3.7 rejects
// them before it is set; the first assumed_gamma counts.
#version 3.7;
#declare C = srgb <0.5, 0.5, 0.5>;
