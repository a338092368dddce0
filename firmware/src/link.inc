; link.inc: the board link of serial_bridge/PROTOCOL.md, board half, as wmr_link.c does it:
; COBS framing with 0x00 delimiters, CRC-16/CCITT-FALSE checked byte by byte as frames are
; decoded, the receiver's checks in the protocol's order, and the transmitter (frame, CRC, COBS
; streamed straight to the USART: no encoded copy in RAM).
        list r=dec

RXF_STARTED equ 0                       ; a byte since the last delimiter
RXF_PZERO   equ 1                       ; the current COBS block ends in an implied zero
RXF_DISCARD equ 2                       ; over-long frame: dropping bytes to the next delimiter

; crc = CRC-16/CCITT-FALSE step over the byte in W (poly 0x1021, MSB first), byte-wise:
; x = (crc >> 8) ^ b; x ^= x >> 4; crc = (crc << 8) ^ (x << 12) ^ (x << 5) ^ x.
crc_update:
        xorwf   crc_h, w
        movwf   crc_x
        swapf   crc_x, w
        andlw   0x0F
        xorwf   crc_x, f                ; x ^= x >> 4
        swapf   crc_x, w
        andlw   0xF0
        xorwf   crc_l, w
        movwf   crc_h                   ; H = L ^ (x << 4)
        movf    crc_x, w
        movwf   crc_t
        bcf     STATUS, C
        rrf     crc_t, f
        bcf     STATUS, C
        rrf     crc_t, f
        bcf     STATUS, C
        rrf     crc_t, w
        xorwf   crc_h, f                ; H ^= x >> 3
        swapf   crc_x, w
        movwf   crc_t
        rlf     crc_t, w
        andlw   0xE0
        xorwf   crc_x, w
        movwf   crc_l                   ; L = (x << 5) ^ x
        return

; W = the payload length of message id W, 255 if the id is unknown (wmr_link_payload_length).
payload_len:
        movwf   tmp2
        xorlw   MSG_HELLO
        btfsc   STATUS, Z
        retlw   4
        movf    tmp2, w
        xorlw   MSG_HELLO_ACK
        btfsc   STATUS, Z
        retlw   8
        movf    tmp2, w
        xorlw   MSG_SENSOR_REPORT
        btfsc   STATUS, Z
        retlw   14
        movf    tmp2, w
        xorlw   MSG_SETPOINT
        btfsc   STATUS, Z
        retlw   8
        movf    tmp2, w
        xorlw   MSG_SIM_SENSOR
        btfsc   STATUS, Z
        retlw   12
        movf    tmp2, w
        xorlw   MSG_BOARD_SETPOINT
        btfsc   STATUS, Z
        retlw   18
        movf    tmp2, w
        xorlw   MSG_HEARTBEAT
        btfsc   STATUS, Z
        retlw   4
        movf    tmp2, w
        xorlw   MSG_FAULT
        btfsc   STATUS, Z
        retlw   4
        movf    tmp2, w
        xorlw   MSG_ESTOP
        btfsc   STATUS, Z
        retlw   4
        retlw   255

rx_restart:
        clrf    rx_len
        clrf    rx_rem
        clrf    rx_flags
        movlw   0xFF
        movwf   crc_h
        movwf   crc_l
        return

; Appends W to the decoded frame; W = 0 on return, or 1 when the frame became over-long.
rx_append:
        movwf   rx_a
        movlw   MAX_FRAME
        subwf   rx_len, w
        btfsc   STATUS, C
        goto    ra_over
        movf    rx_len, w
        addlw   rxbuf
        movwf   FSR
        bcf     STATUS, IRP
        movf    rx_a, w
        movwf   INDF
        incf    rx_len, f
        movf    rx_a, w
        call    crc_update
        retlw   0
ra_over:
        call    rx_restart
        bsf     rx_flags, RXF_DISCARD
        call    rx_count_error
        retlw   1

; One received byte (W), as wmr_link_rx_push. A complete valid frame is handled at once.
rx_byte:
        movwf   rx_b
        btfss   rx_flags, RXF_DISCARD
        goto    rb_normal
        movf    rx_b, f
        btfss   STATUS, Z
        return
        goto    rx_restart
rb_normal:
        movf    rx_b, f
        btfss   STATUS, Z
        goto    rb_data
        btfss   rx_flags, RXF_STARTED
        return                          ; empty frame: idle delimiters are allowed
        movf    rx_rem, f
        btfss   STATUS, Z
        goto    rb_cobs_error           ; a delimiter cut a block
        movf    rx_len, w
        movwf   fr_len
        movf    crc_h, w
        iorwf   crc_l, w
        movwf   fr_crc                  ; 0: the residue of the whole frame is 0
        call    rx_restart
        goto    rx_finish
rb_cobs_error:
        call    rx_restart
        goto    rx_count_error
rb_data:
        bsf     rx_flags, RXF_STARTED
        movf    rx_rem, f
        btfss   STATUS, Z
        goto    rb_block
        ; A code byte: the previous block's implied zero, then a block of (byte - 1) bytes.
        btfss   rx_flags, RXF_PZERO
        goto    rb_code
        movlw   0
        call    rx_append
        iorlw   0
        btfss   STATUS, Z
        return
rb_code:
        decf    rx_b, w
        movwf   rx_rem
        bsf     rx_flags, RXF_PZERO
        incf    rx_b, w
        btfsc   STATUS, Z
        bcf     rx_flags, RXF_PZERO     ; 0xFF: a full block, no implied zero
        return
rb_block:
        movf    rx_b, w
        call    rx_append
        iorlw   0
        btfss   STATUS, Z
        return
        decf    rx_rem, f
        return

rx_count_error:
        incf    err_l, f
        btfsc   STATUS, Z
        incf    err_h, f
        movlw   1
        movwf   rx_errf
        return
rx_crc_error:
        incf    crc_errs, f
        goto    rx_count_error

; The checks of PROTOCOL.md section 1 on the frame in rxbuf (fr_len bytes), then the handler.
rx_finish:
        movlw   MIN_FRAME
        subwf   fr_len, w
        btfss   STATUS, C
        goto    rx_count_error          ; runt
        movf    fr_crc, f
        btfss   STATUS, Z
        goto    rx_crc_error
        movf    rxbuf+0, w
        xorlw   LINK_VERSION
        btfss   STATUS, Z
        goto    rx_count_error
        movf    rxbuf+1, w
        call    payload_len
        movwf   tmp
        incf    tmp, w
        btfsc   STATUS, Z
        goto    rx_count_error          ; unknown id
        movf    tmp, w
        xorwf   rxbuf+3, w
        btfss   STATUS, Z
        goto    rx_count_error          ; len field
        movf    tmp, w
        addlw   MIN_FRAME
        xorwf   fr_len, w
        btfss   STATUS, Z
        goto    rx_count_error          ; decoded length
        ; Field ranges: raw A/D <= 1023, SETPOINT's reserved flags 0.
        movf    rxbuf+1, w
        xorlw   MSG_SIM_SENSOR
        btfss   STATUS, Z
        goto    rf_setpoint
        movf    rxbuf+5, w
        andlw   0xFC
        btfss   STATUS, Z
        goto    rx_count_error
        movf    rxbuf+7, w
        andlw   0xFC
        btfss   STATUS, Z
        goto    rx_count_error
        goto    rx_dispatch
rf_setpoint:
        movf    rxbuf+1, w
        xorlw   MSG_SETPOINT
        btfss   STATUS, Z
        goto    rx_dispatch
        movf    rxbuf+11, w
        andlw   0xFE
        btfss   STATUS, Z
        goto    rx_count_error
rx_dispatch:
        incf    ok_l, f
        btfsc   STATUS, Z
        incf    ok_h, f
        movf    rxbuf+1, w
        xorlw   MSG_HELLO
        btfsc   STATUS, Z
        goto    on_hello
        movf    rxbuf+1, w
        xorlw   MSG_HEARTBEAT
        btfsc   STATUS, Z
        goto    on_heartbeat
        movf    rxbuf+1, w
        xorlw   MSG_SIM_SENSOR
        btfsc   STATUS, Z
        goto    on_sim_sensor
        movf    rxbuf+1, w
        xorlw   MSG_ESTOP
        btfsc   STATUS, Z
        goto    on_estop
        return                          ; SETPOINT (robot role) and board-to-host ids: ignored

; ---- Transmitter ----------------------------------------------------------------------------
; Starts a frame of id W in tx_raw: version, id, seq (then +1), len. Payload with tx_put.
tx_begin:
        movwf   tx_id
        movlw   tx_raw
        movwf   txp
        movlw   LINK_VERSION
        call    tx_put
        movf    tx_id, w
        call    tx_put
        movf    tx_seq, w
        call    tx_put
        incf    tx_seq, f
        movf    tx_id, w
        call    payload_len
        goto    tx_put

; tx_raw[txp++] = W
tx_put:
        movwf   tx_t
        movf    txp, w
        movwf   FSR
        bcf     STATUS, IRP
        movf    tx_t, w
        movwf   INDF
        incf    txp, f
        return

; Appends the CRC (MSB first) and sends 0x00, COBS(frame), 0x00. COBS is streamed: each block's
; code byte is the distance to the next zero of the frame (or its end) + 1. A frame may be sent
; while one is being received (the 10 ms tick's HEARTBEAT): the receiver's CRC is kept aside.
tx_send:
        movf    crc_h, w
        bsf     STATUS, RP0
        movwf   rx_crc_h
        bcf     STATUS, RP0
        movf    crc_l, w
        bsf     STATUS, RP0
        movwf   rx_crc_l
        bcf     STATUS, RP0
        movlw   0xFF
        movwf   crc_h
        movwf   crc_l
        movlw   tx_raw
        movwf   tx_i
ts_crc:
        movf    tx_i, w
        xorwf   txp, w
        btfsc   STATUS, Z
        goto    ts_crc_done
        movf    tx_i, w
        movwf   FSR
        bcf     STATUS, IRP
        movf    INDF, w
        call    crc_update
        incf    tx_i, f
        goto    ts_crc
ts_crc_done:
        movf    crc_h, w
        call    tx_put
        movf    crc_l, w
        call    tx_put
        movlw   0
        call    send_byte
        movlw   tx_raw
        movwf   tx_i                    ; the block's first byte
ts_block:
        movf    tx_i, w
        movwf   tx_z
ts_scan:
        movf    tx_z, w
        xorwf   txp, w
        btfsc   STATUS, Z
        goto    ts_code                 ; the end of the frame
        movf    tx_z, w
        movwf   FSR
        bcf     STATUS, IRP
        movf    INDF, f
        btfsc   STATUS, Z
        goto    ts_code                 ; a zero
        incf    tx_z, f
        goto    ts_scan
ts_code:
        movf    tx_i, w
        subwf   tx_z, w
        addlw   1
        call    send_byte
ts_data:
        movf    tx_i, w
        xorwf   tx_z, w
        btfsc   STATUS, Z
        goto    ts_block_end
        movf    tx_i, w
        movwf   FSR
        bcf     STATUS, IRP
        movf    INDF, w
        call    send_byte
        incf    tx_i, f
        goto    ts_data
ts_block_end:
        movf    tx_z, w
        xorwf   txp, w
        btfsc   STATUS, Z
        goto    ts_done
        incf    tx_z, w
        movwf   tx_i
        goto    ts_block
ts_done:
        movlw   0
        call    send_byte
        bsf     STATUS, RP0
        movf    rx_crc_h, w
        bcf     STATUS, RP0
        movwf   crc_h
        bsf     STATUS, RP0
        movf    rx_crc_l, w
        bcf     STATUS, RP0
        movwf   crc_l
        return

; Sends W: waits for TRMT (the shift register empty), not TXIF: gpsim 0.31's USART loses a byte
; written in the cycle before the previous stop bit ends, and TXIF polling hung (README.md).
send_byte:
        movwf   tx_t2
        bsf     STATUS, RP0
sb_wait:
        btfss   TXSTA, TRMT
        goto    sb_wait
        bcf     STATUS, RP0
        movf    tx_t2, w
        movwf   TXREG
        return
