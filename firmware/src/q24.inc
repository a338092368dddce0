; q24.inc: Q8.24 fixed point on the PIC16 (value = raw / 2^24 in a 32-bit two's complement
; word, little-endian in RAM), the format of serial_bridge/board/wmr_board.c.
;
; Operands in bank 2: MA, MB (4 bytes each). Results replace MA. Every routine expects bank 2
; (RP1 = 1, RP0 = 0) and leaves it so.
;   q_mul    MA = round(MA * MB / 2^24), saturated to +-(2^31 - 1)   (wmr_q24_mul)
;   q_mul16  MA = round(MA * MB / 2^16), saturated                    (scale factors, Q8.40)
;   q_add    MA = sat(MA + MB)                                        (wmr_q24_add)
;   q_sub    MA = sat(MA - MB)                                        (q24_sub)
; Rounding is to nearest on the magnitude (ties away from zero); wmr_q24_mul rounds ties up: they
; differ by one Q8.24 LSB (6e-8) on exact ties only.
;
; The product: |MA| x |MB| by shift and add into the 64-bit register PR, a multiplier byte at a
; time (eight unrolled steps, about 15.5 cycles per bit); a multiplier byte that is 0 costs a
; byte move instead, and the operand with more zero bytes is taken as the multiplier (a gain such
; as 2.0 = 0x02000000 is one byte of work).
        list r=dec

; r = -r (32 bit, in place).
NEG32   macro r
        comf    r+0, f
        comf    r+1, f
        comf    r+2, f
        comf    r+3, f
        incf    r+0, f
        btfsc   STATUS, Z
        incf    r+1, f
        btfsc   STATUS, Z
        incf    r+2, f
        btfsc   STATUS, Z
        incf    r+3, f
        endm

; a += b (32 bit); the carry out is in C.
ADD32   macro a, b
        movf    b+0, w
        addwf   a+0, f
        movf    b+1, w
        btfsc   STATUS, C
        incfsz  b+1, w
        addwf   a+1, f
        movf    b+2, w
        btfsc   STATUS, C
        incfsz  b+2, w
        addwf   a+2, f
        movf    b+3, w
        btfsc   STATUS, C
        incfsz  b+3, w
        addwf   a+3, f
        endm

; a -= b (32 bit).
SUB32   macro a, b
        movf    b+0, w
        subwf   a+0, f
        movf    b+1, w
        btfss   STATUS, C
        incfsz  b+1, w
        subwf   a+1, f
        movf    b+2, w
        btfss   STATUS, C
        incfsz  b+2, w
        subwf   a+2, f
        movf    b+3, w
        btfss   STATUS, C
        incfsz  b+3, w
        subwf   a+3, f
        endm

; mcnt += number of zero bytes of r.
ZEROS   macro r
        movf    r+0, f
        btfsc   STATUS, Z
        incf    mcnt, f
        movf    r+1, f
        btfsc   STATUS, Z
        incf    mcnt, f
        movf    r+2, f
        btfsc   STATUS, Z
        incf    mcnt, f
        movf    r+3, f
        btfsc   STATUS, Z
        incf    mcnt, f
        endm

; Swap byte a and byte b through W and mtmp.
SWAPB   macro a, b
        movf    a, w
        movwf   mtmp
        movf    b, w
        movwf   a
        movf    mtmp, w
        movwf   b
        endm

; One step of the right-shift product: the multiplier's next bit (mb, bit 0) decides whether
; the multiplicand is added to the high half PR+4..PR+7; the high half and the collector mcol
; shift right (the bit leaving the high half is final: a bit of the product's low half).
QM_STEP macro
        local   qs_skip
        rrf     mb, f
        btfss   STATUS, C
        goto    qs_skip
        ADD32   PR+4, MA
qs_skip:
        rrf     PR+7, f
        rrf     PR+6, f
        rrf     PR+5, f
        rrf     PR+4, f
        rrf     mcol, f
        endm

; Multiplier byte k: eight steps (PR+k = the eight product bits they settle), or, for a zero
; byte, the high half moved down a byte.
QM_GROUP macro k
        local   qg_bits, qg_done
        movf    MB+k, w
        btfss   STATUS, Z
        goto    qg_bits
        movf    PR+4, w
        movwf   PR+k
        movf    PR+5, w
        movwf   PR+4
        movf    PR+6, w
        movwf   PR+5
        movf    PR+7, w
        movwf   PR+6
        clrf    PR+7
        goto    qg_done
qg_bits:
        movwf   mb
        call    qm_byte
        movf    mcol, w
        movwf   PR+k
qg_done:
        endm

qm_byte:
        QM_STEP
        QM_STEP
        QM_STEP
        QM_STEP
        QM_STEP
        QM_STEP
        QM_STEP
        QM_STEP
        return

q_mul16:
        bsf     mflags, 0
        goto    qm_go
; MA * MB with MB the multiplier (no swap): q_mul24 for a constant multiplier chosen at assembly.
q_mul_k:
        bcf     mflags, 0
        movf    MA+3, w
        xorwf   MB+3, w
        movwf   msign
        btfss   MA+3, 7
        goto    qmk_a_pos
        NEG32   MA
qmk_a_pos:
        btfss   MB+3, 7
        goto    qm_noswap
        NEG32   MB
        goto    qm_noswap
q_mul:
        bcf     mflags, 0
qm_go:
        movf    MA+3, w
        xorwf   MB+3, w
        movwf   msign                   ; bit 7: the product is negative
        btfss   MA+3, 7
        goto    qm_a_pos
        NEG32   MA
qm_a_pos:
        btfss   MB+3, 7
        goto    qm_b_pos
        NEG32   MB
qm_b_pos:
        ; The multiplier (MB) should be the operand with more zero bytes.
        clrf    mcnt
        ZEROS   MB
        movf    mcnt, w
        movwf   mtmp2                   ; zeros(MB)
        clrf    mcnt
        ZEROS   MA                      ; zeros(MA)
        movf    mtmp2, w
        subwf   mcnt, w                 ; zeros(MA) - zeros(MB): C = 1 if >= 0
        btfss   STATUS, C
        goto    qm_noswap
        btfsc   STATUS, Z
        goto    qm_noswap
        SWAPB   MA+0, MB+0
        SWAPB   MA+1, MB+1
        SWAPB   MA+2, MB+2
        SWAPB   MA+3, MB+3
qm_noswap:
        clrf    PR+4
        clrf    PR+5
        clrf    PR+6
        clrf    PR+7
        QM_GROUP 0
        QM_GROUP 1
        QM_GROUP 2
        QM_GROUP 3
        ; PR = |MA| |MB|. Take bits 24..55 (or 16..47), round on the bit below.
        btfsc   mflags, 0
        goto    qm_ex16
        movf    PR+3, w
        movwf   MA+0
        movf    PR+4, w
        movwf   MA+1
        movf    PR+5, w
        movwf   MA+2
        movf    PR+6, w
        movwf   MA+3
        movf    PR+7, f
        btfss   STATUS, Z
        goto    qm_sat
        btfss   PR+2, 7
        goto    qm_chk
        goto    qm_round
qm_ex16:
        movf    PR+2, w
        movwf   MA+0
        movf    PR+3, w
        movwf   MA+1
        movf    PR+4, w
        movwf   MA+2
        movf    PR+5, w
        movwf   MA+3
        movf    PR+6, w
        iorwf   PR+7, w
        btfss   STATUS, Z
        goto    qm_sat
        btfss   PR+1, 7
        goto    qm_chk
qm_round:
        incf    MA+0, f
        btfsc   STATUS, Z
        incf    MA+1, f
        btfsc   STATUS, Z
        incf    MA+2, f
        btfsc   STATUS, Z
        incf    MA+3, f
qm_chk:
        btfsc   MA+3, 7
        goto    qm_sat
qm_sign:
        btfss   msign, 7
        return
        NEG32   MA
        return
qm_sat:
        movlw   0xFF
        movwf   MA+0
        movwf   MA+1
        movwf   MA+2
        movlw   0x7F
        movwf   MA+3
        goto    qm_sign

q_add:
        movf    MA+3, w
        movwf   mtmp                    ; the sign of a
        xorwf   MB+3, w
        movwf   mtmp2                   ; bit 7: the signs differ (no overflow possible)
        ADD32   MA, MB
        btfsc   mtmp2, 7
        return
qa_check:
        movf    MA+3, w
        xorwf   mtmp, w
        andlw   0x80
        btfsc   STATUS, Z
        return                          ; the result has a's sign: no overflow
        btfsc   mtmp, 7
        goto    qa_min
        movlw   0xFF
        movwf   MA+0
        movwf   MA+1
        movwf   MA+2
        movlw   0x7F
        movwf   MA+3
        return
qa_min:
        clrf    MA+0
        clrf    MA+1
        clrf    MA+2
        movlw   0x80
        movwf   MA+3
        return

q_sub:
        movf    MA+3, w
        movwf   mtmp
        xorwf   MB+3, w
        movwf   mtmp2                   ; bit 7: the signs differ (overflow possible)
        SUB32   MA, MB
        btfss   mtmp2, 7
        return
        goto    qa_check

; MA (int32) clamped to int16 in MA+0, MA+1 (wmr_q24_to_scaled16's clamp).
clamp16:
        btfsc   MA+3, 7
        goto    c16_neg
        movf    MA+3, w
        iorwf   MA+2, w
        btfss   STATUS, Z
        goto    c16_max
        btfss   MA+1, 7
        return
c16_max:
        movlw   0xFF
        movwf   MA+0
        movlw   0x7F
        movwf   MA+1
        return
c16_neg:
        comf    MA+3, w
        btfss   STATUS, Z
        goto    c16_min
        comf    MA+2, w
        btfss   STATUS, Z
        goto    c16_min
        btfsc   MA+1, 7
        return
c16_min:
        clrf    MA+0
        movlw   0x80
        movwf   MA+1
        return

; ---- The law's variables: banks 2 and 3, addressed directly ------------------------------
; The law runs with RP1 = 1: RP0 = 0 selects bank 2 (MA, MB, PR, the scratch and most of the
; variables), RP0 = 1 bank 3 (the rest). Every routine of this file is entered and left in bank 2.
; Bank-2 variables are copied inline (8 cycles); bank-3 ones through FSR with IRP = 1 (the
; routines below, 2 words a use instead of 16).
LD4     macro r, v
        if (v) >= 0x190
        movlw   low (v)
        if r == MA
        call    ld3_a
        else
        call    ld3_b
        endif
        else
        movf    (v)+0, w
        movwf   r+0
        movf    (v)+1, w
        movwf   r+1
        movf    (v)+2, w
        movwf   r+2
        movf    (v)+3, w
        movwf   r+3
        endif
        endm
LDA     macro v
        LD4     MA, v
        endm
LDB     macro v
        LD4     MB, v
        endm
STA     macro v
        if (v) >= 0x190
        movlw   low (v)
        call    st3_a
        else
        movf    MA+0, w
        movwf   (v)+0
        movf    MA+1, w
        movwf   (v)+1
        movf    MA+2, w
        movwf   (v)+2
        movf    MA+3, w
        movwf   (v)+3
        endif
        endm
; W = the low byte of a bank-3 variable's address.
ld3_a:
        movwf   FSR
        bsf     STATUS, IRP
        movf    INDF, w
        movwf   MA+0
        incf    FSR, f
        movf    INDF, w
        movwf   MA+1
        incf    FSR, f
        movf    INDF, w
        movwf   MA+2
        incf    FSR, f
        movf    INDF, w
        movwf   MA+3
        bcf     STATUS, IRP
        return
ld3_b:
        movwf   FSR
        bsf     STATUS, IRP
        movf    INDF, w
        movwf   MB+0
        incf    FSR, f
        movf    INDF, w
        movwf   MB+1
        incf    FSR, f
        movf    INDF, w
        movwf   MB+2
        incf    FSR, f
        movf    INDF, w
        movwf   MB+3
        bcf     STATUS, IRP
        return
st3_a:
        movwf   FSR
        bsf     STATUS, IRP
        movf    MA+0, w
        movwf   INDF
        incf    FSR, f
        movf    MA+1, w
        movwf   INDF
        incf    FSR, f
        movf    MA+2, w
        movwf   INDF
        incf    FSR, f
        movf    MA+3, w
        movwf   INDF
        bcf     STATUS, IRP
        return
; A 32-bit constant into MA / MB.
LDAK    macro k
        movlw   (k) & 0xFF
        movwf   MA+0
        movlw   ((k) >> 8) & 0xFF
        movwf   MA+1
        movlw   ((k) >> 16) & 0xFF
        movwf   MA+2
        movlw   ((k) >> 24) & 0xFF
        movwf   MA+3
        endm
LDBK    macro k
        movlw   (k) & 0xFF
        movwf   MB+0
        movlw   ((k) >> 8) & 0xFF
        movwf   MB+1
        movlw   ((k) >> 16) & 0xFF
        movwf   MB+2
        movlw   ((k) >> 24) & 0xFF
        movwf   MB+3
        endm
; d = a * b, d = a * k, d = a + b, d = a - b (variables in banks 2/3, k a constant).
QMUL    macro d, a, b
        LDA     a
        LDB     b
        call    q_mul
        STA     d
        endm
QMULK   macro d, a, k
        LDA     a
        LDBK    k
        QMULC   k
        STA     d
        endm
; MA = MA * k, k in MB: a constant with two or more zero bytes is the multiplier as it stands
; (decided here, at assembly time); otherwise q_mul decides.
; Exactly as wmr_q24_mul: x * 1.0 is x (no code), x * 2.0 is sat(x + x).
QMULC   macro k
        if (k) == 0x01000000
        else
        if (k) == 0x02000000
        movf    MA+0, w
        movwf   MB+0
        movf    MA+1, w
        movwf   MB+1
        movf    MA+2, w
        movwf   MB+2
        movf    MA+3, w
        movwf   MB+3
        call    q_add
        else
        if (((k) & 0xFF) == 0) + ((((k) >> 8) & 0xFF) == 0) + ((((k) >> 16) & 0xFF) == 0) + ((((k) >> 24) & 0xFF) == 0) >= 2
        call    q_mul_k
        else
        call    q_mul
        endif
        endif
        endif
        endm
QADD    macro d, a, b
        LDA     a
        LDB     b
        call    q_add
        STA     d
        endm
QSUB    macro d, a, b
        LDA     a
        LDB     b
        call    q_sub
        STA     d
        endm
; MA = clamp(MA, -k, k), k > 0 (the C core's clamp_half_pi and the sat of (38)). Uses CSV.
CLAMPK  macro k
        local   ck_low, ck_keep, ck_done
        STA     CSV
        LDBK    k
        call    q_sub                   ; MA - k
        btfsc   MA+3, 7
        goto    ck_low
        movf    MA+0, w
        iorwf   MA+1, w
        iorwf   MA+2, w
        iorwf   MA+3, w
        btfsc   STATUS, Z
        goto    ck_low
        LDAK    k                       ; above k
        goto    ck_done
ck_low:
        LDA     CSV
        LDBK    k
        call    q_add                   ; MA + k
        btfss   MA+3, 7
        goto    ck_keep
        LDAK    k                       ; below -k
        NEG32   MA
        goto    ck_done
ck_keep:
        LDA     CSV
ck_done:
        endm
