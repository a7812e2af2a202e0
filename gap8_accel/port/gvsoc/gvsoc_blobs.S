/* The model image and the input tensor embedded in a GVSOC bench image: the build copies them
 * to gvsoc_model.bin and gvsoc_input.bin in the assembler's include path (CMakeLists.txt). */
  .section .rodata.gvsoc_blobs, "a"
  .balign 16
  .global gvsoc_model
gvsoc_model:
  .incbin "gvsoc_model.bin"
gvsoc_model_end:
  .balign 16
  .global gvsoc_input
gvsoc_input:
  .incbin "gvsoc_input.bin"
gvsoc_input_end:
  .balign 4
  .global gvsoc_model_size
gvsoc_model_size:
  .word gvsoc_model_end - gvsoc_model
  .global gvsoc_input_size
gvsoc_input_size:
  .word gvsoc_input_end - gvsoc_input
